#!/usr/bin/python3
# copy expert set; add iid gaussian noise (sigma mm) to val-split position targets; optionally constant offset
import shutil, sys, h5py, numpy as np
src,dst,sig=sys.argv[1],sys.argv[2],float(sys.argv[3])/1000
mode=sys.argv[4] if len(sys.argv)>4 else 'iid'
shutil.copyfile(src,dst)
rng=np.random.default_rng(7)
with h5py.File(dst,'r+') as f:
    names=[x.decode() for x in f['mask/val'][()]]
    for n in names:
        a=f['data'][n]['actions'][()]
        if mode=='iid':
            a[:,:3]+=rng.normal(0,sig,(len(a),3))
        elif mode=='off':  # constant per-episode xy offset of magnitude sig in random direction
            th=rng.uniform(0,2*np.pi); a[:,0]+=sig*np.cos(th); a[:,1]+=sig*np.sin(th)
        f['data'][n]['actions'][...]=a
print('ok',len(names))
