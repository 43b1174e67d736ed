# Regenerates the rbslam_eval fixtures in this folder: python3 make_fixtures.py (run here).
import math, random
def mm(A,B): return [[sum(A[i][k]*B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def mv(A,v): return [sum(A[i][k]*v[k] for k in range(3)) for i in range(3)]
def T(A): return [[A[j][i] for j in range(3)] for i in range(3)]
def rpy(r,p,y):
    cr,sr,cp,sp,cy,sy=math.cos(r),math.sin(r),math.cos(p),math.sin(p),math.cos(y),math.sin(y)
    Rx=[[1,0,0],[0,cr,-sr],[0,sr,cr]];Ry=[[cp,0,sp],[0,1,0],[-sp,0,cp]];Rz=[[cy,-sy,0],[sy,cy,0],[0,0,1]]
    return mm(Rz,mm(Ry,Rx))
def quat(R):
    w=math.sqrt(max(0,1+R[0][0]+R[1][1]+R[2][2]))/2
    x=math.sqrt(max(0,1+R[0][0]-R[1][1]-R[2][2]))/2
    y=math.sqrt(max(0,1-R[0][0]+R[1][1]-R[2][2]))/2
    z=math.sqrt(max(0,1-R[0][0]-R[1][1]+R[2][2]))/2
    x=math.copysign(x,R[2][1]-R[1][2]); y=math.copysign(y,R[0][2]-R[2][0]); z=math.copysign(z,R[1][0]-R[0][1])
    return x,y,z,w
def cross(a,b): return [a[1]*b[2]-a[2]*b[1],a[2]*b[0]-a[0]*b[2],a[0]*b[1]-a[1]*b[0]]
K=72; r=7.0
gt=[]
for k in range(K):
    th=2*math.pi*k/K
    p=[r*math.cos(th), r*math.sin(th), 0.3*math.sin(3*th)]
    zc=[-math.cos(th),-math.sin(th),0.0]; yc=[0,0,-1.0]; xc=cross(yc,zc)
    R=[[xc[i],yc[i],zc[i]] for i in range(3)]
    gt.append((0.1*k, p, R))
def write(name, poses, comment):
    with open(name,'w') as f:
        f.write('# '+comment+'\n# timestamp tx ty tz qx qy qz qw\n')
        for t,p,R in poses:
            q=quat(R)
            f.write('%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n'%(t,p[0],p[1],p[2],q[0],q[1],q[2],q[3]))
write('gt_circle.txt', gt, 'circle of radius 7 m, 72 poses, 0.1 s apart, z = 0.3 sin(3 theta)')
s=2.0; Ra=rpy(math.radians(10),math.radians(-20),math.radians(30)); ta=[1.0,2.0,3.0]
rng=random.Random(1)
est=[]
for t,p,R in gt:
    x=[c/s for c in mv(T(Ra),[p[i]-ta[i] for i in range(3)])]
    est.append((t+rng.uniform(-0.005,0.005), x, mm(T(Ra),R)))
write('est_sim3.txt', est, 'gt_circle.txt mapped by the inverse of gt_S_est = (s 2, rpy 10 -20 30 deg, t 1 2 3 m); timestamps jittered by +-5 ms')
write('two_poses.txt', est[:2], 'only two poses')
lines=open('est_sim3.txt').read().splitlines()
open('bad_row.txt','w').write('\n'.join(lines[:3]+[' '.join(lines[3].split()[:7])]+lines[4:8])+'\n')
b=lines[3].split(); b[3]='nan'
open('bad_nan.txt','w').write('\n'.join(lines[:1]+[lines[2], ' '.join(b)]+lines[4:8])+'\n')
b=lines[2].split(); b.append('extra')
open('bad_text.txt','w').write('\n'.join(lines[:1]+[' '.join(b)]+lines[3:8])+'\n')
b=lines[2].split(); b[7]='0.9'; b[4]='0.5'
open('bad_quaternion.txt','w').write('\n'.join(lines[:1]+[' '.join(b)]+lines[3:8])+'\n')
open('bad_order.txt','w').write('\n'.join(lines[:1]+[lines[3], lines[2]]+lines[4:8])+'\n')
with open('landmarks_cov.txt','w') as f:
    f.write('# 20 landmarks in the estimate frame (ground-truth box [-2,2]^2 x [-1.5,1.5] mapped like est_sim3.txt); rows 4, 8, ... without covariance\n')
    for i in range(20):
        g=[rng.uniform(-2,2),rng.uniform(-2,2),rng.uniform(-1.5,1.5)]
        x=[c/s for c in mv(T(Ra),[g[k]-ta[k] for k in range(3)])]
        A=[[rng.gauss(0,0.05) for _ in range(3)] for _ in range(3)]
        C=mm(A,T(A))
        for k in range(3): C[k][k]+=1e-4
        if i%4==3: f.write('%.9f %.9f %.9f\n'%tuple(x)); continue
        f.write('%.9f %.9f %.9f '%tuple(x)+' '.join('%.9g'%C[a][b] for a in range(3) for b in range(3))+'\n')
open('bad_landmarks.txt','w').write('# bad\n1 2\n')
line=[]
for k in range(10):
    zc=[0.0,1.0,0.0]; yc=[0,0,-1.0]; xc=cross(yc,zc)
    line.append((0.5*k, [0.5*k,0.0,0.0], [[xc[i],yc[i],zc[i]] for i in range(3)]))
write('line_gt.txt', line, 'straight line along x, camera looking at +y, 10 poses 0.5 m apart')
