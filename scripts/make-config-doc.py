#!/usr/bin/env python3
"""Regenerates docs/CONFIG.md from `ncslam track --print-config` (names, defaults, meanings).

    build/apps/ncslam track --print-config | scripts/make-config-doc.py > docs/CONFIG.md

The tracker_config test checks that every parameter is documented.
"""
import sys

INTRO = {
    'tracking': 'How frames are tracked: the memory pool size K used per frame, the two '
                'ablations, and the loss / re-localisation rules.',
    'preprocess': 'Depth preprocessing (paper III-A): range gate, edge-preserving denoising, '
                  'flying pixels, outliers, normals, target mask.',
    'features': '2D keypoints inside the target mask, lifted to 3D with depth and normals. ORB '
                'is the default: measured within ~0.1 deg of AKAZE/SIFT at close range, the '
                'only one that holds up at long range with sparse lidar depth, and 3-5x faster.',
    'matching': 'Descriptor matching between the current frame and each reference frame.',
    'filter': 'The 3D consistency filter of the matches (distances, normal angles, '
              'handedness): what keeps symmetric targets from flipping.',
    'ransac': 'RANSAC over 3-point samples with the closed-form Umeyama fit: the coarse pose.',
    'pool': 'The memory pool of keyframes: insertion rules, bound, visibility test for the '
            'K-selection.',
    'graph': 'The current frame\'s window of the keyframe graph (eq. 2-4, docs/ARCHITECTURE.md '
             'section 3) solved by Ceres.',
    'recon': 'The reconstruction (docs/RECONSTRUCTION.md): voxel size rule, the rounds run in '
             'the background, the field factors\' weights, what refined keyframes may do.',
}

HEADER = """# Tracker configuration

Every parameter of `ncslam track` (and `ncslam demo`) has a default; a YAML file given with
`--config FILE.yaml` overrides any subset, nested by section:

```yaml
tracking:
  memory_frames: 8
features:
  detector: akaze
  max_features: 600
```

`ncslam track --print-config [--config FILE.yaml]` prints the full configuration that would be
used, with these descriptions as comments; `run.yaml` of every run records it. An unknown
parameter, a value of the wrong type or out of range is an error that names the file and the
parameter. Units: metres, radians unless the name says `_deg`; pixels for image sizes.

The command-line flags `--no-temporal` and `--no-3d-filter` set `tracking.temporal` and
`tracking.use_3d_filter` to false (the paper's two ablations).

Every numeric parameter has an accepted range (the table is in
`frontends/parameter_ranges.cc`): a value outside it, or not a number, is an error naming the
file, the parameter, its range and the value, before anything runs.

This file is generated: `build/apps/ncslam track --print-config | scripts/make-config-doc.py`.
"""


def main():
    stack, rows, order = [], {}, []
    for line in sys.stdin.read().splitlines():
        if not line.strip():
            continue
        depth = (len(line) - len(line.lstrip())) // 2
        key, rest = line.strip().split(':', 1)
        stack = stack[:depth]
        if not rest.strip():
            stack.append(key)
            continue
        value, _, meaning = rest.partition('#')
        section = stack[0] if stack else key
        if section not in rows:
            rows[section] = []
            order.append(section)
        meaning, _, accepted = meaning.partition('; range ')
        rows[section].append(('.'.join(stack + [key]), value.strip(), meaning.strip(),
                              accepted.strip() or '—'))
    out = [HEADER]
    for section in order:
        out += ['## `%s`' % section, '', INTRO.get(section, ''), '',
                '| parameter | default | meaning | range |', '|---|---|---|---|']
        out += ['| `%s` | %s | %s | %s |' % row for row in rows[section]]
        out.append('')
    sys.stdout.write('\n'.join(out))


if __name__ == '__main__':
    main()
