# usage: python3 set_wall_tractions.py CHECKPOINT MU_PW BETA_DEG (needs h5py, numpy)
# Wall tractions of the sets that have them (checkpoint /measurement/setK/wall), against the same
# sets' sigma_zz of the wall column and extrapolated sigma_xz; P_h from the same sets' phi.
import h5py, numpy as np, math, sys
fn=sys.argv[1]; f=h5py.File(fn,'r')
mupw=float(sys.argv[2]); beta=float(sys.argv[3])
sets=[k for k in f['measurement'] if k.startswith('set') and 'wall' in f['measurement'][k]]
print(fn, 'sets with wall:', sets)
acc={}
for k in sets:
    g=f['measurement'][k]
    for name in ('phi','vx','stress_zz','stress_xz'): acc.setdefault(name,[]).append(g[name][:])
    acc.setdefault('tw',[]).append(g['wall/shear_stress'][:]); acc.setdefault('sw',[]).append(g['wall/normal_stress'][:])
m={k:np.mean(v,axis=0) for k,v in acc.items()}
phi=np.nan_to_num(m['phi']); dy=1.0; nz=phi.shape[1]
Ph=6/math.pi*math.cos(math.radians(beta))*(np.flipud(np.cumsum(np.flipud(phi),axis=0))-0.5*phi)*dy
vmax=np.nanmax(m['vx']); rows=[]
for side,w,n in ((0,0,1),(1,nz-1,nz-2)):
    H=dy*np.sum(phi[:,w]>=0.3)
    for i in range(phi.shape[0]):
        y=(i+0.5)*dy
        if phi[i,w]<0.3 or not m['vx'][i,w]>=0.05*vmax or y<1: continue
        tw=abs(m['tw'][i,side]); sw=abs(m['sw'][i,side]); szz=-m['stress_zz'][i,w]
        ex=abs(1.5*m['stress_xz'][i,w]-0.5*m['stress_xz'][i,n])
        rows.append((y,tw,sw,szz,ex,Ph[i,w]))
r=np.array(rows); S=lambda c: r[:,c].sum()
print('bins %d  tau/sigma = %.3f mu_pw (bins %.2f-%.2f)  sigma_w/P_h %.3f  szz_col/P_h %.3f  sigma_w/szz_col %.3f'%(len(r), S(1)/S(2)/mupw, (r[:,1]/r[:,2]).min()/mupw, (r[:,1]/r[:,2]).max()/mupw, S(2)/S(5), S(3)/S(5), S(2)/S(3)))
print('c_w: contacts tau/(mu_pw P_h) %.3f   extrapolated sigma_xz %.3f   sliding with sigma_zz %.3f'%(S(1)/(mupw*S(5)), S(4)/(mupw*S(5)), S(3)/S(5)))
