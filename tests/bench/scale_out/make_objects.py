#!/usr/bin/env python3
"""Writes N objects for the sharding benchmark (docs/benchmarks.md): the five YCB meshes of
../shared/data/objects (metres) in turn, each scaled by 0.85-1.15 and turned by a random rotation
(seeded, so the set is the same every time), as OBJ files in OUT_DIR plus OUT_DIR/objects.txt.

    make_objects.py SHARED_DATA_DIR OUT_DIR [N=100]
"""
import math
import random
import sys

NAMES = ['YcbBanana', 'YcbMustardBottle', 'YcbTomatoSoupCan', 'YcbPowerDrill', 'YcbGelatinBox']


def rotation(axis, angle):
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1 - c
    return [[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t]]


def main():
    data, out, n = sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 100
    random.seed(14)
    sources = {name: open(f'{data}/objects/{name}.obj').read().splitlines() for name in NAMES}
    files = []
    for k in range(n):
        name = NAMES[k % len(NAMES)]
        scale = random.uniform(0.85, 1.15)
        axis = [random.gauss(0, 1) for _ in range(3)]
        length = math.sqrt(sum(a * a for a in axis))
        r = rotation([a / length for a in axis], random.uniform(0, 2 * math.pi))
        lines = []
        for line in sources[name]:
            if line.startswith('v '):
                p = [float(t) for t in line.split()[1:4]]
                lines.append('v %.7f %.7f %.7f' % tuple(scale * sum(r[i][j] * p[j] for j in range(3)) for i in range(3)))
            elif line.startswith(('vn ', 'mtllib', 'usemtl')):
                continue  # normals would need turning too; the material file is not there
            elif line.startswith('f '):
                lines.append('f ' + ' '.join(t.split('/')[0] for t in line.split()[1:]))
            else:
                lines.append(line)
        files.append(f'{out}/obj{k:03d}_{name}.obj')
        with open(files[-1], 'w') as f:
            f.write('\n'.join(lines) + '\n')
    with open(f'{out}/objects.txt', 'w') as f:
        f.write('\n'.join(files) + '\n')


if __name__ == '__main__':
    main()
