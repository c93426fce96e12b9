# Robotiq 2F-85 adaptive parallel gripper (PickNikRobotics/ros2_robotiq_gripper 3b6cf8f,
# robotiq_description/urdf/robotiq_2f_85_macro.urdf.xacro). Schema: docs/grippers.md.
#
# Frames (mm). The xacro's base link: x along the finger motion (left finger on +x), z from the
# palm toward the fingertips. G, the gripper frame: y_G = x_base, z_G = z_base, x_G = -y_base
# (finger 2 = the left finger on +y, finger 1 = the right one).
# The four-bar (left finger, in G's (y, z)): left_knuckle_joint at (30.60114, 54.90452), axis
# (0, -1, 0) of the base = +x of G, 0 ... 0.8 rad (0 open, 0.8 closed); the finger link at
# (31.52616, -3.76347) of the knuckle; the fingertip joint at (5.63134, 47.18515) of the finger,
# turned by -theta (mimic), so the fingertip link keeps the base's axes and its origin is at
#   pivot + Rx(theta) (37.1575, 43.42168),   crank = (31.52616 + 5.63134, -3.76347 + 47.18515).
# The inner knuckle (pivot (12.7, 61.42), mimic) closes the parallelogram; it and the outer
# knuckle with its finger bar turn with theta and carry collision boxes (below).
# T, the tip frame (x across, y toward the object, z along the finger), sits on the fingertip link
# origin turned by +pi/2 about z of the link (p_T = (y, -x, z) of left_finger_tip_link): the mount
# template (templates/mounts/robotiq_2f85.yaml) writes its STL back in that link frame.
#
# Boxes: bounding boxes of the maker's collision meshes in their link frames (metres x 1000),
# re-expressed in G's axes: left_knuckle.stl (x -7.47 ... 37.39, y -8.08 ... 8.48,
# z -9.85 ... 10.25), left_finger.stl moved by the finger joint (x 17.03 ... 45.61, y -14.4 ... 12.8,
# z -10.02 ... 49.39 of the knuckle), left_inner_knuckle.stl (x -6.0 ... 43.16, y -17.35 ... 17.65,
# z -5.97 ... 49.42), left_finger_tip.stl behind its pad (x -20.3 ... 5.96, y -14.3 ... 12.7,
# z -5.98 ... 51.02, and the lip below the pad x -23.72 ... -20.3, z -5.98 ... 10), robotiq_base.stl
# in three slabs (z -3.35 ... 50: x, y within 37.5; 50 ... 70: x within 42.5, y within 10;
# 70 ... 90: x within 24.4, y within 10).
tipforge_gripper: 1
name: robotiq_2f85
description: >-
  Robotiq 2F-85: parallel four-bar fingers, knuckle 0 (open) ... 0.8 rad (closed); the pads open
  to about 85 mm and rise about 13.5 mm along the finger as they close.
mount: robotiq_2f85
kinematics: four_bar
four_bar:
  pivot_mm: [30.60114, 54.90452]
  crank_mm: [37.1575, 43.42168]
  angle_rad: [0, 0.8]            # left_knuckle_joint <limit lower="0.0" upper="0.8">
  links:
    - name: outer knuckle
      pivot_mm: [30.60114, 54.90452]
      boxes:
        - name: knuckle
          centre_mm: [-0.2, 14.96, 0.2]
          size_mm: [16.56, 44.86, 20.1]
        - name: finger bar
          centre_mm: [0.8, 31.32, 19.685]
          size_mm: [27.2, 28.58, 59.41]
    - name: inner knuckle
      pivot_mm: [12.7, 61.42]
      boxes:
        - name: inner knuckle
          centre_mm: [-0.15, 18.58, 21.725]
          size_mm: [35.0, 49.16, 55.39]
# Grip force per finger (N), the pull test's F: the xacro's gripper_max_force default, 235 N
# (the 2F-85 datasheet gives 20 ... 235 N); the joints' effort limit is 50. Lower this to the force
# you command.
grip_force_n: 235
fingers:
  default: stock
  stock:
    description: fingertip link behind the stock pad
    tip_offset_mm: 0
    boxes:                       # in T
      - name: fingertip link
        centre_mm: [-0.8, 7.17, 22.52]
        size_mm: [27.0, 26.26, 57.0]
      - name: fingertip lip
        centre_mm: [-0.8, 22.01, 2.01]
        size_mm: [26.6, 3.42, 15.98]
base_boxes:                      # in G
  - name: housing
    centre_mm: [0, 0, 23.325]
    size_mm: [75, 75, 53.35]
  - name: knuckle housings
    centre_mm: [0, 0, 60]
    size_mm: [20, 85, 20]
  - name: palm
    centre_mm: [0, 0, 80]
    size_mm: [20, 48.8, 20]
