# tipforge job: fingertips for a lab that grasps household objects (cans, bottles, boxes, fruit),
# trained on generic shapes only: the built-in cylinder, box and sphere scaled to household sizes
# (`scale`, docs/job-file.md). The YCB meshes of ../shared/data are the held-out test and are not
# used here. Schema: docs/job-file.md; what this job gives and why it was chosen:
# docs/design-notes.md, "A household training set (issue 12)".
#
# How the grasps were chosen (before any test on YCB objects, by the shape families a household
# lab meets):
#  - cylinders of radius 15, 25 and 35 mm (a handle or banana, a can, a bottle) grasped across the
#    side at mid-height with the fingers along the axis (t = the axis), as from above a standing
#    can or a lying bottle: the pad sees the circle across X^F;
#  - a box face-on (a carton's side) and across two opposite vertical edges (a carton held at its
#    corners), fingers along the edges;
#  - spheres of radius 17.6 and 26.4 mm (fruit) through the equator.
# Every grasp is symmetric (a half turn of the shape swaps c1 and c2). Coordinates are in the
# unscaled shape's millimetres (`scale` acts like a mesh unit): the cylinder is r 20 mm, h 50 mm,
# the sphere r 22 mm, the box 40 x 30 x 50 mm (`tipforge shapes --list`).
tipforge_job: 1
seed: 1

objects:
  - name: cylinder_r15       # r 15 mm, h 37.5 mm
    shape: cylinder
    scale: 0.75
    grasps:
      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1], label: cylinder}
  - name: cylinder_r25       # r 25 mm, h 62.5 mm
    shape: cylinder
    scale: 1.25
    grasps:
      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1], label: cylinder}
  - name: cylinder_r35       # r 35 mm, h 87.5 mm
    shape: cylinder
    scale: 1.75
    grasps:
      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1], label: cylinder}
  - name: box_face           # 40 x 30 x 50 mm, across the 30 x 50 mm faces (40 mm)
    shape: box
    grasps:
      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1], label: face}
  - name: box_edges          # across two opposite vertical edges (50 mm)
    shape: box
    grasps:
      - {c1: [-20, -15, 0], c2: [20, 15, 0], t: [0, 0, 1], label: edge}
  - name: sphere_r18         # r 17.6 mm
    shape: sphere
    scale: 0.8
    grasps:
      - {c1: [-22, 0, 0], c2: [22, 0, 0], t: [0, 0, 1], label: sphere}
  - name: sphere_r26         # r 26.4 mm
    shape: sphere
    scale: 1.2
    grasps:
      - {c1: [-22, 0, 0], c2: [22, 0, 0], t: [0, 0, 1], label: sphere}

fingertip:
  width: 15        # mm, across the finger (the Baxter tip body is 15 mm wide)
  length: 20       # mm, along the finger
  depth: 10        # mm, contact cuboid depth
  sampling: 0.5    # mm

# The example grasps only define contact geometry: the range covers all of them (30 … 70 mm).
grasping:
  min_opening: 10
  max_opening: 75

cluster:
  k_max: 6
