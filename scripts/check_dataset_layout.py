#!/usr/bin/python3
"""Checks a Playground dataset file against the layout of dataset/dataset.h, as h5py sees it.

Usage: /usr/bin/python3 scripts/check_dataset_layout.py FILE.h5 [FILE.h5 ...]

Checks groups, dataset shapes and dtypes, compression (chunked, shuffle, gzip), attributes and
their Python types (strings must come back as str: variable-length UTF-8), the named observation
keys against obs/state, 0/1 flags, keyframe steps/offsets/state magic, the masks and the total.
Optional camera images obs/rgb (pg-render, pg-collect --obs rgb): uint8 N x H x W x 3, one image per
chunk, in every episode or in none, one size for the whole file.
Prints every problem as "FILE: OBJECT: what" and exits 1 if there is any (2 on usage errors),
else prints one summary line and exits 0. Uses Debian's h5py and numpy (python3-h5py).
"""
import json
import sys

import h5py
import numpy as np

OBS_KEYS = {  # name: (first column of obs/state, columns)
    "ee_pos": (0, 3), "ee_rpy": (3, 3), "gripper": (6, 2), "block_pos": (8, 3), "block_rpy": (11, 3),
    "door": (14, 1), "drawer": (15, 1), "buttons": (16, 3),
}
KINDS = {"expert", "play", "random"}
STATE_MAGIC = (0x54534750).to_bytes(4, "little")  # physics::kStateMagic, "PGST"


class Checker:
    def __init__(self, path):
        self.path = path
        self.problems = []
        self.rgb_sizes = {}  # episode name: (H, W) of its obs/rgb

    def bad(self, obj, what):
        self.problems.append(f"{self.path}: {obj}: {what}")

    def attr(self, obj, name, types, what):
        if name not in obj.attrs:
            self.bad(obj.name, f"attribute '{name}' missing")
            return None
        v = obj.attrs[name]
        if isinstance(v, np.ndarray) and v.shape == () and v.dtype.kind in "iuf":
            v = v[()]
        if not isinstance(v, types):
            self.bad(obj.name, f"attribute '{name}': expected {what}, got {type(v).__name__} {v!r:.60}")
            return None
        return v

    def str_array_attr(self, obj, name, n):
        if name not in obj.attrs:
            self.bad(obj.name, f"attribute '{name}' missing")
            return
        v = obj.attrs[name]
        if not isinstance(v, np.ndarray) or v.ndim != 1 or len(v) != n:
            self.bad(obj.name, f"attribute '{name}': expected {n} strings, got {v!r:.80}")
            return
        if not all(isinstance(s, str) for s in v):
            self.bad(obj.name, f"attribute '{name}': elements are not str (fixed-length strings?)")

    def dataset(self, group, name, shape, dtype):
        """The array of group[name] if it exists with this shape (None = any size) and dtype."""
        full = f"{group.name.rstrip('/')}/{name}"
        if name not in group:
            self.bad(full, "missing")
            return None
        d = group[name]
        if not isinstance(d, h5py.Dataset):
            self.bad(full, "expected a dataset")
            return None
        if len(d.shape) != len(shape) or any(w is not None and w != g for w, g in zip(shape, d.shape)):
            want = " x ".join("any" if w is None else str(w) for w in shape)
            self.bad(full, f"expected {want}, got {' x '.join(map(str, d.shape))}")
            return None
        if d.dtype != np.dtype(dtype):
            self.bad(full, f"expected {np.dtype(dtype)}, got {d.dtype}")
            return None
        if d.chunks is None or d.compression != "gzip" or not d.shuffle:
            self.bad(full, f"expected chunked + shuffle + gzip, got chunks={d.chunks} "
                           f"compression={d.compression} shuffle={d.shuffle}")
        a = d[()]
        if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
            self.bad(full, "non-finite values")
        return a

    def images(self, g, n):
        """obs/rgb: uint8 n x H x W x 3, chunked one image per chunk, shuffle + gzip (not read whole)."""
        full = g.name + "/obs/rgb"
        d = g["obs"]["rgb"]
        if not isinstance(d, h5py.Dataset):
            self.bad(full, "expected a dataset")
            return
        if d.ndim != 4 or d.shape[0] != n or d.shape[3] != 3 or d.shape[1] < 1 or d.shape[2] < 1:
            self.bad(full, f"expected {n} x H x W x 3 (H, W >= 1), got {' x '.join(map(str, d.shape))}")
            return
        if d.dtype != np.dtype("u1"):
            self.bad(full, f"expected uint8, got {d.dtype}")
            return
        if d.chunks != (1, d.shape[1], d.shape[2], 3) or d.compression != "gzip" or not d.shuffle:
            self.bad(full, f"expected one image per chunk + shuffle + gzip, got chunks={d.chunks} "
                           f"compression={d.compression} shuffle={d.shuffle}")
        d[0]  # the first image decompresses
        self.rgb_sizes[g.name.rsplit("/", 1)[-1]] = (d.shape[1], d.shape[2])

    def json_attr(self, obj, name):
        s = self.attr(obj, name, str, "a str")
        if s is None:
            return None
        try:
            return json.loads(s)
        except ValueError as e:
            self.bad(obj.name, f"attribute '{name}': invalid JSON ({e})")
            return None

    def episode(self, g, kind):
        n = self.attr(g, "num_samples", (int, np.integer), "an integer")
        self.attr(g, "seed", (int, np.integer), "an integer")
        if kind == "expert" or "task" in g.attrs:
            task = self.attr(g, "task", str, "a str")
            if kind == "expert" and not task:
                self.bad(g.name, "an expert episode needs a non-empty 'task'")
        if n is None:
            return 0
        n = int(n)
        if n < 1:
            self.bad(g.name, f"num_samples is {n}")
            return 0
        self.dataset(g, "actions", (n, 8), "f8")
        if "obs" not in g or not isinstance(g["obs"], h5py.Group):
            self.bad(g.name + "/obs", "missing group")
        else:
            state = self.dataset(g["obs"], "state", (n, 19), "f8")
            for key, (first, cols) in OBS_KEYS.items():
                v = self.dataset(g["obs"], key, (n, cols), "f8")
                if v is not None and state is not None and not np.array_equal(v, state[:, first:first + cols]):
                    self.bad(f"{g.name}/obs/{key}", f"differs from obs/state columns {first}..{first + cols - 1}")
            lights = self.dataset(g["obs"], "lights", (n, 3), "u1")
            if lights is not None and not np.isin(lights, (0, 1)).all():
                self.bad(g.name + "/obs/lights", "values other than 0 and 1")
            if "rgb" in g["obs"]:
                self.images(g, n)
        if "next_obs" not in g or not isinstance(g["next_obs"], h5py.Group):
            self.bad(g.name + "/next_obs", "missing group")
        else:
            self.dataset(g["next_obs"], "state", (n, 19), "f8")
        self.dataset(g, "rewards", (n,), "f8")
        dones = self.dataset(g, "dones", (n,), "u1")
        if dones is not None:
            if not np.isin(dones, (0, 1)).all():
                self.bad(g.name + "/dones", "values other than 0 and 1")
            elif dones[-1] != 1:
                self.bad(g.name + "/dones", "the last step is not done")
        if "states" not in g or not isinstance(g["states"], h5py.Group):
            self.bad(g.name + "/states", "missing group")
            return n
        st = g["states"]
        steps = self.dataset(st, "keyframe_steps", (None,), "i8")
        blob = self.dataset(st, "bytes", (None,), "u1")
        if steps is None or blob is None:
            return n
        k = len(steps)
        offsets = self.dataset(st, "offsets", (k + 1,), "i8")
        if k == 0 or steps[0] != 0:
            self.bad(st.name + "/keyframe_steps", "must start at 0")
        elif np.any(np.diff(steps) <= 0) or steps[-1] > n:
            self.bad(st.name + "/keyframe_steps", f"must increase strictly and stay <= {n}: {steps[:8]}...")
        if offsets is None:
            return n
        if offsets[0] != 0 or np.any(np.diff(offsets) <= 0) or offsets[-1] != len(blob):
            self.bad(st.name + "/offsets", f"inconsistent with {len(blob)} bytes: {offsets[:8]}...")
            return n
        for i in range(k):
            if bytes(blob[offsets[i]:offsets[i] + 4]) != STATE_MAGIC:
                self.bad(st.name + "/bytes", f"keyframe {i} does not start with the state magic 'PGST'")
                break
        return n

    def run(self):
        try:
            f = h5py.File(self.path, "r")
        except (OSError, ValueError) as e:
            self.bad("/", f"not a readable HDF5 file ({e})")
            return
        with f:
            for name in f:
                if name not in ("data", "mask"):
                    self.bad("/" + name, "unexpected top-level object")
            if "data" not in f or not isinstance(f["data"], h5py.Group):
                self.bad("/data", "missing")
                return
            d = f["data"]
            total = self.attr(d, "total", (int, np.integer), "an integer")
            env = self.json_attr(d, "env_args")
            if env is not None and not (isinstance(env, dict) and isinstance(env.get("env_name"), str)):
                self.bad("/data", "attribute 'env_args': expected a JSON object with a string 'env_name'")
            self.json_attr(d, "config")
            kind = self.attr(d, "kind", str, "a str")
            if kind is not None and kind not in KINDS:
                self.bad("/data", f"attribute 'kind': '{kind}' is not one of {sorted(KINDS)}")
            self.attr(d, "seed", (int, np.integer), "an integer")
            for hz in ("control_hz", "physics_hz"):
                v = self.attr(d, hz, (float, np.floating), "a float")
                if v is not None and not v > 0:
                    self.bad("/data", f"attribute '{hz}' is {v}")
            h = self.attr(d, "model_hash", str, "a str")
            if h is not None and (len(h) != 16 or any(c not in "0123456789abcdef" for c in h)):
                self.bad("/data", f"attribute 'model_hash': '{h}' is not 16 hex digits")
            self.attr(d, "git", str, "a str")
            self.str_array_attr(d, "obs_names", 19)
            self.str_array_attr(d, "action_names", 8)
            episodes, samples = [], 0
            for name, g in d.items():
                if not isinstance(g, h5py.Group):
                    self.bad(g.name, "expected an episode group")
                    continue
                episodes.append(name)
                samples += self.episode(g, kind)
            if total is not None and int(total) != samples:
                self.bad("/data", f"attribute 'total' is {total}, the episodes hold {samples}")
            splits = {}
            if "mask" in f:
                for split, m in f["mask"].items():
                    if not isinstance(m, h5py.Dataset) or m.ndim != 1:
                        self.bad(m.name, "expected a 1-D dataset of strings")
                        continue
                    info = h5py.check_string_dtype(m.dtype)
                    if info is None or info.length is not None or info.encoding != "utf-8":
                        self.bad(m.name, f"expected variable-length UTF-8 strings, got {m.dtype} {info}")
                        continue
                    if m.size and (m.chunks is None or m.compression != "gzip"):
                        self.bad(m.name, "expected chunked + gzip")
                    names = list(m.asstr()[()])
                    if not all(isinstance(s, str) for s in names):
                        self.bad(m.name, "elements are not str")
                    for s in names:
                        if s not in d:
                            self.bad(m.name, f"names episode '{s}', which is not in /data")
                    if len(set(names)) != len(names):
                        self.bad(m.name, "names an episode twice")
                    splits[split] = len(names)
            rgb = ""
            if self.rgb_sizes:
                missing = [e for e in episodes if e not in self.rgb_sizes]
                if missing:
                    self.bad(f"/data/{missing[0]}/obs/rgb", f"missing ({len(missing)} of {len(episodes)} episodes "
                                                            "have no images, the others have)")
                sizes = sorted(set(self.rgb_sizes.values()))
                if len(sizes) > 1:
                    self.bad("/data", f"obs/rgb images of several sizes: {sizes}")
                rgb = f", rgb {sizes[0][0]} x {sizes[0][1]}"
            self.summary = (f"{self.path}: OK: {kind} dataset, {len(episodes)} episodes, {samples} samples, "
                            f"masks {splits}{rgb}")


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    failed = False
    for path in argv[1:]:
        c = Checker(path)
        c.run()
        for p in c.problems:
            print(p, file=sys.stderr)
        if c.problems:
            failed = True
        else:
            print(c.summary)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
