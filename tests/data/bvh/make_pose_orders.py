# Generates pose_zxy.bvh, pose_zyx.bvh, pose_yxz.bvh: one random pose written with three rotation
# channel orders (decomposition checked by recomposing). Run: python3 make_pose_orders.py
import math, os, random
random.seed(7)
def axis_mat(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    if axis == 'X': return [[1,0,0],[0,c,-s],[0,s,c]]
    if axis == 'Y': return [[c,0,s],[0,1,0],[-s,0,c]]
    return [[c,-s,0],[s,c,0],[0,0,1]]
def mul(a,b): return [[sum(a[i][k]*b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def compose(order, angles):
    m=[[1,0,0],[0,1,0],[0,0,1]]
    for ax,an in zip(order,angles): m=mul(m,axis_mat(ax,an))
    return m
def decompose(m, order):
    # brute-force-free: solve by the standard formulas, then verify
    i,j,k = ['XYZ'.index(c) for c in order]
    s = 1 if (j-i)%3==1 else -1
    b = math.asin(max(-1,min(1,s*m[i][k])))
    a = math.atan2(-s*m[j][k], m[k][k])
    c = math.atan2(-s*m[i][j], m[i][i])
    return [math.degrees(a), math.degrees(b), math.degrees(c)]
joints = [  # name, parent, offset (cm)
  ('Hips', -1, (0, 95, 0)), ('Spine', 0, (0, 12, 1)), ('Head', 1, (0, 50, 3)),
  ('LeftUpLeg', 0, (9, -3, 0)), ('LeftLeg', 3, (0, -44, 1)), ('LeftFoot', 4, (0, -42, -2))]
frames = []
for f in range(3):
    mats = []
    for j in joints:
        ang = [random.uniform(-80, 80), random.uniform(-60, 60), random.uniform(-170, 170)]
        mats.append(compose('XYZ', ang))
    root = (random.uniform(-20,20), 90 + random.uniform(-5,5), random.uniform(-20,20))
    frames.append((root, mats))
for order in ['ZXY', 'ZYX', 'YXZ']:
    lines = ['HIERARCHY']
    depth = 0
    def block(idx, d):
        name, parent, off = joints[idx]
        pad = '  ' * d
        out = [pad + ('ROOT ' if parent < 0 else 'JOINT ') + name, pad + '{',
               pad + '  OFFSET %.4f %.4f %.4f' % off]
        ch = ' '.join(c + 'rotation' for c in order)
        out.append(pad + ('  CHANNELS 6 Xposition Yposition Zposition ' + ch if parent < 0 else '  CHANNELS 3 ' + ch))
        kids = [c for c in range(len(joints)) if joints[c][1] == idx]
        for c in kids: out += block(c, d + 1)
        if not kids: out += [pad + '  End Site', pad + '  {', pad + '    OFFSET 0.0000 -4.0000 12.0000', pad + '  }']
        out.append(pad + '}')
        return out
    lines += block(0, 0)
    lines += ['MOTION', 'Frames: %d' % len(frames), 'Frame Time: 0.0333333']
    dfs = []
    def walk(i):
        dfs.append(i)
        for c in range(len(joints)):
            if joints[c][1] == i: walk(c)
    walk(0)
    for root, mats in frames:
        vals = list(root)
        for i in dfs:
            ang = decompose(mats[i], order)
            m2 = compose(order, ang)
            assert max(abs(m2[r][c]-mats[i][r][c]) for r in range(3) for c in range(3)) < 1e-12
            vals += ang
        lines.append(' '.join('%.8f' % v for v in vals))
    open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'pose_%s.bvh' % order.lower()), 'w').write('\n'.join(lines) + '\n')
print('ok')
