# As cell-shape-model.py at square cells R/reach, with each lane's runs trimmed to its disk.
# python3 cell-trim-model.py REACH (needs numpy); thirteenth session
import numpy as np, math
rng=np.random.default_rng(1)
import sys
dr=1.0; h=1.3*dr; R=2*h; reach=int(sys.argv[1]); cs=R/reach
nx,ny=120,60
xs,ys=np.meshgrid(np.arange(nx)*dr+0.5,np.arange(ny)*dr+0.5)
x=(xs.ravel()+rng.uniform(-0.15,0.15,xs.size)); y=(ys.ravel()+rng.uniform(-0.15,0.15,xs.size))
ncx=int(math.ceil(nx*dr/cs))+1; ncy=int(math.ceil(ny*dr/cs))+1
cx=np.floor(x/cs).astype(int); cy=np.floor(y/cs).astype(int)
cell=cy*ncx+cx
order=np.lexsort((np.arange(x.size),cell))
cnt=np.bincount(cell,minlength=ncx*ncy); start=np.concatenate([[0],np.cumsum(cnt)])
def run(cy_,c0,c1):
    c0=max(c0,0); c1=min(c1,ncx-1)
    return start[cy_*ncx+c0], start[cy_*ncx+c1+1]
tot_cur=tot_trim=tot_nb=0; ns=0
interior=[i for i in range(0,len(order)-8,8)]
for s in interior:
    lanes=order[s:s+8]
    if len(set(cy[lanes]))!=1: continue
    if cx[lanes].min()<3 or cx[lanes].max()>ncx-5 or cy[lanes[0]]<3 or cy[lanes[0]]>ncy-5: continue
    ns+=1
    r=cy[lanes[0]]
    for oy in range(-reach,reach+1):
        row=r+oy
        lo=min(run(row,cx[a]-reach,cx[a]+reach)[0] for a in lanes); hi=max(run(row,cx[a]-reach,cx[a]+reach)[1] for a in lanes)
        tot_cur+=hi-lo
        # trimmed
        los=[];his=[]
        for a in lanes:
            ylo=row*cs; yhi=(row+1)*cs
            dy=max(0.0, ylo-y[a], y[a]-yhi)
            if dy>=R: continue
            dxm=math.sqrt(R*R-dy*dy)*1.001
            c0=max(int(math.floor((x[a]-dxm)/cs)),cx[a]-reach); c1=min(int(math.floor((x[a]+dxm)/cs)),cx[a]+reach)
            l,hh=run(row,c0,c1); los.append(l); his.append(hh)
        if los: tot_trim+=max(his)-min(los)
    for a in lanes:
        d2=(x-x[a])**2+(y-y[a])**2
        tot_nb+=np.count_nonzero(d2<R*R)-1
print("subgroups",ns,"candidates per subgroup: current %.1f trimmed %.1f; neighbours per lane %.1f"%(tot_cur/ns,tot_trim/ns,tot_nb/ns/8))
