# tipforge job: fingertip pads for the Robotiq 2F-85 from the paper's six training shapes and the
# same example grasps as examples/baxter/job.yaml (see there for how they were chosen). The pad is
# the stock pad's flat face, 22 x 38 mm (templates/mounts/robotiq_2f85.yaml); the printed pad
# replaces the stock pad on the fingertip link (STL in robotiq_85_left_finger_tip_link). The stock
# pad stands only 4.96 mm proud of the link, so the contact cuboid is 6 mm deep: the base plate keeps
# the printed surface from dipping more than 2 mm below the stock face (deeper pads are shifted out).
# Plan and check with `--gripper robotiq_2f85`. The elbow picks K = 2 here (corner and edge
# together): the shallow cuboid and the long pad make them alike (docs/design-notes.md, "Why the
# 2F-85 example clusters to K = 2"). Schema: docs/job-file.md.
tipforge_job: 1
seed: 1

objects:
  # Corner: the body diagonal (70.7 mm), fingers horizontal.
  - shape: box               # 40 x 30 x 50 mm
    grasps:
      - {c1: [-20, -15, -25], c2: [20, 15, 25], t: [0.6, -0.8, 0], label: corner}
  # Corner: opposite corners of the hexagon at opposite ends (68.1 mm).
  - shape: hexagonal_prism   # 40 mm across flats, length 50 mm
    grasps:
      - {c1: [23.094, 0, 25], c2: [-23.094, 0, -25], t: [0, -1, 0], label: corner}
  # Edge: the top rim of one slanted side to the bottom rim of the other (52.5 mm).
  - shape: triangular_prism  # side 45 mm, length 50 mm
    grasps:
      - {c1: [-8, 5.629, 25], c2: [8, 5.629, -25], t: [0, 1, 0], label: edge}
  # Edge: the top rim to the bottom rim, 60 degrees around the axis (53.9 mm).
  - shape: cylinder          # r 20 mm, h 50 mm
    grasps:
      - {c1: [-20, 0, 25], c2: [-10, 17.3205, -25], t: [-0.866, 0.5, 0], label: edge}
  # Curved: a horizontal chord 32 degrees above the equator (37.3 mm), fingers pointing up.
  - shape: sphere            # r 22 mm
    grasps:
      - {c1: [-18.657, 0, 11.658], c2: [18.657, 0, 11.658], t: [0, 0, 1], label: curved}
  # Curved: across the cone 10 mm above its middle, where it is 12.2 mm wide, fingers pointing up.
  - shape: cone              # r 22 mm, h 45 mm
    grasps:
      - {c1: [-6.1111, 0, 10], c2: [6.1111, 0, 10], t: [0, 0, 1], label: curved}

fingertip:
  width: 22      # mm, across the finger: the stock pad's
  length: 38     # mm, along the finger: the stock pad's
  depth: 6       # mm, contact cuboid depth
  sampling: 0.5    # mm

# The example grasps only define contact geometry: the range covers all of them (12 … 71 mm), inside
# the 2F-85's 0.1 … 85 mm pad-to-pad range.
grasping:
  min_opening: 10
  max_opening: 75

cluster:
  k_max: 6

solid:
  mount: robotiq_2f85
