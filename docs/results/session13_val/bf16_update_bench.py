# The timing behind docs/learning.md "bfloat16 products" (thirteenth session): one update of a 3 x H MLP
# (input 80, output 240, batch 512, Adam) with the input layer, the hidden layers and the output layer
# in float32 (0) or bfloat16 (1). Run: /usr/bin/python3 docs/results/session13_val/bf16_update_bench.py
import torch, time
import torch.nn.functional as F
torch.set_num_threads(1)
bf=torch.bfloat16
def lin(l,h,b):
    if b: return F.linear(h.to(bf), l.weight.to(bf), l.bias.to(bf))
    return l(h.float())
def run(H, first, hid, out):
    dims=[80]+[H]*3
    ls=[torch.nn.Linear(a,b) for a,b in zip(dims[:-1],dims[1:])]; o=torch.nn.Linear(H,240)
    ps=[p for l in ls+[o] for p in l.parameters()]
    opt=torch.optim.Adam(ps,1e-3); x=torch.randn(512,80)
    for it in range(50):
        if it==10: t=time.time()
        h=x
        for i,l in enumerate(ls): h=F.relu(lin(l,h, first if i==0 else hid))
        y=lin(o,h,out).float(); loss=(y**2).mean(); opt.zero_grad(); loss.backward(); opt.step()
    return (time.time()-t)/40*1000
for H in (512,1024):
    for cfg in [(0,0,0),(0,1,0),(0,1,1),(1,1,1)]:
        print(H, cfg, "%.1f ms"%run(H,*cfg))
