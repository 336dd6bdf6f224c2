# The 8 lanes' shared candidate stream of the subgroup neighbour passes, modelled on a jittered
# lattice (h = 1.3 dr): candidates per subgroup for cells R/rx wide and R/ry tall.
# python3 cell-shape-model.py RX RY (needs numpy); thirteenth session, notes/2026-12-16-session-13.md
import numpy as np, math, sys
rng=np.random.default_rng(1)
dr=1.0; h=1.3*dr; R=2*h
rx=int(sys.argv[1]); ry=int(sys.argv[2]); csx=R/rx; csy=R/ry
nx,ny=120,60
xs,ys=np.meshgrid(np.arange(nx)*dr+0.5,np.arange(ny)*dr+0.5)
x=(xs.ravel()+rng.uniform(-0.15,0.15,xs.size)); y=(ys.ravel()+rng.uniform(-0.15,0.15,xs.size))
ncx=int(math.ceil(nx*dr/csx))+1; ncy=int(math.ceil(ny*dr/csy))+1
cx=np.floor(x/csx).astype(int); cy=np.floor(y/csy).astype(int)
cell=cy*ncx+cx
order=np.lexsort((np.arange(x.size),cell))
cnt=np.bincount(cell,minlength=ncx*ncy); start=np.concatenate([[0],np.cumsum(cnt)])
def run(cy_,c0,c1):
    c0=max(c0,0); c1=min(c1,ncx-1)
    return start[cy_*ncx+c0], start[cy_*ncx+c1+1]
tot=0; ns=0; nt=0
for s in range(0,len(order)-8,8):
    lanes=order[s:s+8]
    nt+=1
    if len(set(cy[lanes]))!=1: continue
    if cx[lanes].min()<rx+1 or cx[lanes].max()>ncx-rx-3 or cy[lanes[0]]<ry+1 or cy[lanes[0]]>ncy-ry-3: continue
    ns+=1
    r=cy[lanes[0]]
    for oy in range(-ry,ry+1):
        row=r+oy
        lo=min(run(row,cx[a]-rx,cx[a]+rx)[0] for a in lanes); hi=max(run(row,cx[a]-rx,cx[a]+rx)[1] for a in lanes)
        tot+=hi-lo
print("cells %.2f x %.2f dr, reach %d x %d: candidates per subgroup %.1f (subgroups in one cell row: %d of %d)"%(csx,csy,rx,ry,tot/ns,ns,nt))
