#!/usr/bin/python3
"""The pg-train networks in Python (Debian python3-torch), mirroring learning/nets.h.

A run directory's model.pt is torch.load()-able: a dict name -> tensor with the parameter and
buffer names below; model.json says which modules exist (method, obs, config). Usage:
  pg_models.py check RUN_DIR INPUT.pt     compare with a C++ action distribution (test)
  pg_models.py bench METHOD CONFIG_JSON --steps N --threads T --batch B --kappa K
                                          ms per training step of the same model (benchmark)
Load a model yourself with:  net = load(run_dir); net.eval()
"""
import json
import sys
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

STATE_DIM, ACTION_DIM, PROPRIO_DIM, NUM_TASKS = 22, 8, 8, 18


def feature_dims(c):
    """(feature size, proprioceptive feature size) of learning/data.h Featurize."""
    rf = c.get("rot_features", 0)
    return ({2: 34, 3: 31}.get(rf, 28), 11) if rf else (STATE_DIM, PROPRIO_DIM)


def featurize(state, c):
    """learning/data.h Featurize on [..., 22] raw states: Euler angles as rotation-matrix columns."""
    if not c.get("rot_features", 0):
        return state

    def cols(r, p, y):
        cr, sr, cp, sp, cy, sy = r.cos(), r.sin(), p.cos(), p.sin(), y.cos(), y.sin()
        return torch.stack([cy * cp, sy * cp, -sp, cy * sp * sr - sy * cr, sy * sp * sr + cy * cr, cp * sr], -1)

    s = state.double()
    b = cols(s[..., 11], s[..., 12], s[..., 13]).float()
    out = torch.cat([s[..., 0:3], cols(s[..., 3], s[..., 4], s[..., 5]), s[..., 6:11], b.double(), s[..., 14:22]], -1).float()
    if c.get("rot_features", 0) == 2:
        # The block relative to the gripper, in the world frame and in the block's frame (float
        # columns, double products, as learning/data.cpp).
        d = s[..., 8:11] - s[..., 0:3]
        c0, c1 = b[..., 0:3].double(), b[..., 3:6].double()
        c2 = torch.linalg.cross(c0, c1)
        rel = torch.cat([d, (c0 * d).sum(-1, keepdim=True), (c1 * d).sum(-1, keepdim=True), (c2 * d).sum(-1, keepdim=True)], -1)
        out = torch.cat([out, rel.float()], -1)
    elif c.get("rot_features", 0) == 3:
        out = torch.cat([out, (s[..., 8:11] - s[..., 0:3]).float()], -1)
    return out


def linear_bf16(x, layer):
    """learning/nets.cpp LinearBf16: x, W and b rounded to bfloat16; the product rounded to
    bfloat16, then the bias added (and the sum rounded)."""
    bf = torch.bfloat16
    return torch.matmul(x.to(bf), layer.weight.to(bf).t()) + layer.bias.to(bf)


class PgNet(nn.Module):
    def __init__(self, method, obs, c, img_hw=(0, 0)):
        super().__init__()
        self.method, self.obs, self.c = method, obs, c
        if c.get("vel_frames", 0):
            raise ValueError("vel_frames > 0 (the policy's motion features) is not implemented in pg_models.py")
        if c.get("noise_cond", 0):
            raise ValueError("noise_cond 1 (the noise level as a policy input) is not implemented in pg_models.py")
        if c.get("policy_goal", 2) != 2:
            raise ValueError("policy_goal < 2 (the policy reads less of the goal than the proposal) is not implemented in pg_models.py")
        if obs == "rgb":
            self.conv1 = nn.Conv2d(3, 32, 8, stride=4)
            self.conv2 = nn.Conv2d(32, 64, 4, stride=2)
            self.conv3 = nn.Conv2d(64, 64, 3, stride=1)
            self.vis_fc1 = nn.Linear(128, 256)
            self.vis_fc2 = nn.Linear(256, c["image_embed"])
        F_DIM, self.proprio = feature_dims(c)
        fd = F_DIM if obs == "state" else c["image_embed"] + self.proprio
        self.goal_proprio = c.get("goal_proprio", 1)
        g_state = F_DIM if self.goal_proprio else F_DIM - self.proprio
        gd = 0 if method in ("bc", "mtbc") else (g_state if obs == "state" else c["image_embed"])
        self.goal_delta = c.get("goal_delta", 0) if obs == "state" else 0
        pin = fd + gd * (2 if self.goal_delta else 1) + (c["z_dim"] if method == "lmp" else 0) + (NUM_TASKS if method == "mtbc" else 0)
        if method == "lmp":
            H = c["encoder_hidden"]
            if c.get("encoder_mlp", 0):
                self.recog_mlp = nn.ModuleList([nn.Linear(fd * c["recog_frames"], H), nn.Linear(H, H)])
                self.recog_out = nn.Linear(H, 2 * c["z_dim"])
            else:
                self.recog_rnn = nn.GRU(fd, H, batch_first=True, bidirectional=True)
                self.recog_out = nn.Linear(2 * H, 2 * c["z_dim"])
            layers, n = [], fd + gd
            for _ in range(c["prior_layers"]):
                layers.append(nn.Linear(n, c["prior_hidden"]))
                n = c["prior_hidden"]
            layers.append(nn.Linear(n, 2 * c["z_dim"]))
            self.prior = nn.ModuleList(layers)
        if c.get("policy_mlp", 0):
            dims = [pin + 2 * c.get("fourier", 0)] + [c["policy_hidden"]] * c["policy_layers"]
            self.policy_mlp = nn.ModuleList([nn.Linear(a, b) for a, b in zip(dims[:-1], dims[1:])])
        else:
            self.policy_rnn = nn.GRU(pin, c["policy_hidden"], num_layers=c["policy_layers"], batch_first=True)
        self.policy_out = nn.Linear(c["policy_hidden"], c.get("chunk", 1) * ACTION_DIM * 3 * c["mixtures"])
        self.register_buffer("norm_mean", torch.zeros(F_DIM))
        self.register_buffer("norm_std", torch.ones(F_DIM))
        if c.get("fourier", 0):  # random Fourier features of the policy's input (a buffer of the model)
            self.register_buffer("fourier_proj", torch.zeros(pin, c["fourier"]))

    def features(self, states, images=None):
        z = (states - self.norm_mean) / self.norm_std
        if self.obs == "state":
            return z
        B, T = images.shape[:2]
        x = images.reshape(B * T, *images.shape[2:]).permute(0, 3, 1, 2).float() / 255.0
        x = self.conv3(F.relu(self.conv2(F.relu(self.conv1(x)))))
        N, C, h, w = x.shape
        att = torch.softmax(x.reshape(N, C, h * w), -1).reshape(N, C, h, w)
        ys = torch.linspace(-1, 1, h).view(1, 1, h, 1)
        xs = torch.linspace(-1, 1, w).view(1, 1, 1, w)
        kp = torch.cat([(att * xs).sum((2, 3)), (att * ys).sum((2, 3))], 1)
        e = self.vis_fc2(F.relu(self.vis_fc1(kp))).reshape(B, T, -1)
        return torch.cat([e, z[..., : self.proprio]], -1)

    def goal(self, feat_last):
        if self.obs == "state":
            return feat_last if self.goal_proprio else feat_last[..., self.proprio :]
        return feat_last[..., : self.c["image_embed"]]

    def recognize(self, feats):
        H = self.c["encoder_hidden"]
        if hasattr(self, "recog_mlp"):
            x = feats.reshape(feats.shape[0], -1)
            for layer in self.recog_mlp:
                x = F.relu(layer(x))
            return self.recog_out(x).chunk(2, -1)
        out, _ = self.recog_rnn(feats)
        h = torch.cat([out[:, -1, :H], out[:, 0, H:]], -1)
        return self.recog_out(h).chunk(2, -1)

    def propose(self, feat0, goal):
        x = torch.cat([feat0, goal], -1)
        for i, layer in enumerate(self.prior):
            x = layer(x)
            if i + 1 < len(self.prior):
                x = F.relu(x)
        return x.chunk(2, -1)

    def policy_input(self, feats, goal=None, z=None, task=None):
        B, T = feats.shape[:2]
        parts = [feats]
        if goal is not None:
            parts.append(goal.unsqueeze(1).expand(B, T, goal.shape[-1]))
            if self.goal_delta:
                now = feats if self.goal_proprio else feats[..., self.proprio :]
                parts.append(goal.unsqueeze(1) - now)
        if z is not None:
            parts.append(z.unsqueeze(1).expand(B, T, z.shape[-1]))
        if task is not None:
            parts.append(F.one_hot(task, NUM_TASKS).float().unsqueeze(1).expand(B, T, NUM_TASKS))
        return torch.cat(parts, -1)

    def policy(self, inp, h=None):
        if hasattr(self, "policy_mlp"):
            out = inp
            if hasattr(self, "fourier_proj"):
                p = inp @ self.fourier_proj
                out = torch.cat([inp, torch.sin(p), torch.cos(p)], -1)
            bf16 = self.c.get("bf16", 0)  # hidden-to-hidden (1) and output (2) products in bfloat16
            for i, layer in enumerate(self.policy_mlp):
                out = F.relu(linear_bf16(out, layer) if bf16 > 0 and i > 0 else layer(out))
            if bf16 > 1:
                o = linear_bf16(out, self.policy_out).float()
            else:
                o = self.policy_out(out.float())
        else:
            out, h = self.policy_rnn(inp, h)
            o = self.policy_out(out)
        # With action chunks (config "chunk" k > 1): k steps' dimensions, step-major (step i at 8i..8i+7).
        o = o.view(*o.shape[:-1], self.c.get("chunk", 1) * ACTION_DIM, 3 * self.c["mixtures"])
        logits, means, log_scales = o.chunk(3, -1)
        if self.c.get("joint_mixture", 0):  # one set of weights (dimension 0's) for every dimension
            logits = logits[..., :1, :].expand_as(logits)
        return (logits, means, log_scales), h

    def loss(self, states, actions, eps=None, task=None, images=None):
        """Whole-window loss (every step, recognition over every frame): the recurrent layout's;
        the benchmark times it on feature-sized inputs."""
        c = self.c
        T = states.shape[1]
        feats = self.features(states, images)
        steps = feats[:, : T - 1]
        goal = z = None
        kl = torch.zeros(())
        if self.method in ("lmp", "gcbc"):
            goal = self.goal(feats[:, T - 1])
        if self.method == "lmp":
            mq, lq = self.recognize(feats)
            mp, lp = self.propose(feats[:, 0], goal)
            z = mq + torch.exp(0.5 * lq) * eps
            kl = gaussian_kl(mq, lq, mp, lp).mean()
        m, _ = self.policy(self.policy_input(steps, goal, z, task if self.method == "mtbc" else None))
        nll = -modl_log_prob(m, actions[:, : T - 1], c["bins"], c["log_scale_min"]).sum(-1).mean()
        total = nll + c["beta"] * kl if self.method == "lmp" else nll
        return total, nll, kl


def quantize(x, bins):
    step = 2.0 / (bins - 1)
    return torch.round((x.clamp(-1, 1) + 1) / step) * step - 1


def modl_log_prob(m, x, bins, log_scale_min):
    logits, means, log_scales = m
    x = quantize(x, bins).unsqueeze(-1)
    half = 1.0 / (bins - 1)
    log_s = log_scales.clamp_min(log_scale_min)
    inv_s = torch.exp(-log_s)
    c = x - means
    plus, minus = inv_s * (c + half), inv_s * (c - half)
    diff = torch.sigmoid(plus) - torch.sigmoid(minus)
    mid = inv_s * c
    log_pdf_mid = mid - log_s - 2.0 * F.softplus(mid) + torch.log(torch.tensor(2.0 * half, dtype=mid.dtype))
    interior = torch.where(diff > 1e-5, torch.log(diff.clamp_min(1e-12)), log_pdf_mid)
    log_p = torch.where(x < -1 + 0.5 * half, plus - F.softplus(plus),
                        torch.where(x > 1 - 0.5 * half, -F.softplus(minus), interior))
    return torch.logsumexp(log_p + torch.log_softmax(logits, -1), -1)


def bin_probs(m, bins, log_scale_min):
    logits, means, log_scales = (t.unsqueeze(-2) for t in m)
    xs = torch.linspace(-1, 1, bins, dtype=means.dtype).view(*([1] * (means.dim() - 2)), bins)
    return torch.exp(modl_log_prob((logits, means, log_scales), xs, bins, log_scale_min))


def gaussian_kl(mq, lq, mp, lp):
    d = mq - mp
    return (0.5 * (lp - lq + (torch.exp(lq) + d * d) * torch.exp(-lp) - 1.0)).sum(-1)


def load(run_dir):
    spec = json.load(open(run_dir + "/model.json"))
    net = PgNet(spec["method"], spec["obs"], spec["config"], (spec["img_h"], spec["img_w"]))
    net.load_state_dict(torch.load(run_dir + "/model.pt"))
    return net, spec


def check(run_dir, io_path):
    net, spec = load(run_dir)
    net.eval()
    io = torch.load(io_path)
    c = spec["config"]
    with torch.no_grad():
        f = net.features(featurize(io["state"].view(1, 1, -1), c))
        goal = net.goal(net.features(featurize(io["goal"].view(1, 1, -1), c))[:, 0])
        mu, _ = net.propose(f[:, 0], goal)
        m, _ = net.policy(net.policy_input(f, goal, mu))
        probs = bin_probs(m, c["bins"], c["log_scale_min"]).reshape(ACTION_DIM, c["bins"])
    dz = (mu.view(-1) - io["z"]).abs().max().item()
    dp = (probs - io["probs"]).abs().max().item()
    print(f"max |z_py - z_cpp| = {dz:.3g}, max |p_py - p_cpp| = {dp:.3g} over {probs.numel()} bin probabilities")
    if dz > 1e-5 or dp > 1e-6:
        print("MISMATCH")
        return 1
    print("same action distribution")
    return 0


def bench(method, config_json, steps, threads, batch, kappa):
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    c = json.loads(config_json)
    if method != "lmp":
        c.setdefault("beta", 0.0)
    net = PgNet(method, "state", c)
    opt = torch.optim.Adam(net.parameters(), lr=c["lr"], betas=(c["adam_beta1"], c["adam_beta2"]), eps=c["adam_eps"])
    states = torch.randn(batch, kappa, feature_dims(c)[0])
    actions = torch.rand(batch, kappa, ACTION_DIM) * 2 - 1
    eps = torch.randn(batch, c.get("z_dim", 1))
    times = []
    for i in range(steps + 3):
        t0 = time.perf_counter()
        opt.zero_grad(set_to_none=True)
        total, _, _ = net.loss(states, actions, eps)
        total.backward()
        if c["grad_clip"] > 0:
            torch.nn.utils.clip_grad_norm_(net.parameters(), c["grad_clip"])
        opt.step()
        if i >= 3:
            times.append(time.perf_counter() - t0)
    times.sort()
    print(f"python {method}: median {1000 * times[len(times) // 2]:.2f} ms/step")


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "check":
        sys.exit(check(sys.argv[2], sys.argv[3]))
    if len(sys.argv) >= 4 and sys.argv[1] == "bench":
        a = dict(zip(sys.argv[4::2], sys.argv[5::2]))
        bench(sys.argv[2], sys.argv[3], int(a.get("--steps", 20)), int(a.get("--threads", 2)),
              int(a.get("--batch", 64)), int(a.get("--kappa", 48)))
        sys.exit(0)
    print(__doc__)
    sys.exit(2)
