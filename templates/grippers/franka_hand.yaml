# Franka Emika hand (Franka Robotics, franka_description 1.0.1): two prismatic fingers driven together.
# Schema: docs/grippers.md. On this hand a printed fingertip replaces the whole finger, screwed to
# the finger carriage (templates/mounts/franka_hand.yaml).
#
# Frames (mm). The xacro (robot_ee/franka_hand): finger_joint1 (leftfinger) at z = 58.4 mm of the
# hand frame, prismatic along +y 0 ... 40 mm; finger_joint2 (rightfinger) the same turned by pi about
# z (mimic). Both finger frames sit on y = 0 with the fingers closed, and the stock rubber tips then
# touch (their grasping faces at y = -0.02 mm of each finger frame).
# G, the gripper frame: the hand frame moved 58.4 mm along z (level with the finger frames),
# finger 2 = leftfinger on +y, finger 1 = rightfinger on -y. T, a finger's tip frame (tipforge's
# convention: x across, y toward the object, z along the finger) is the finger link frame turned by
# pi about z: p_T = (-x, -y, z) of the finger frame. So each T sits at |y| = travel in G:
#   offset = tip_offset_mm + travel, tip_offset_mm = 0.
# The mount template writes its STL back in the finger link frame (mount link_frame).
#
# Collision boxes: the xacro's finger boxes (screw mount, carriage sledge, diagonal finger) in T;
# the printed tip reproduces those parts, and its pad block is the tip body the planner adds. The
# hand: the bounding box of hand.stl (x -31.64 ... 31.62, y -103.99 ... 100.43, z -25.92 ... 65.96 mm
# of the hand frame), moved into G.
tipforge_gripper: 1
name: franka_hand
description: >-
  Franka Emika hand: each finger travels 0 ... 40 mm (stroke 80 mm); a printed finger replaces the
  stock finger on the carriage.
mount: franka_hand
kinematics: prismatic
finger_travel_mm: [0, 40]        # finger_joint1/2 <limit lower="0.0" upper="0.04">
# Grip force per finger (N), the pull test's F: the finger joints' effort limit,
# <limit effort="100"> in franka_hand.xacro (the hand's documented continuous force is lower; lower
# this to what your controller commands).
grip_force_n: 100
fingers:
  default: stock
  stock:
    description: stock finger geometry (screw mount, sledge, diagonal finger) as the printed finger reproduces it
    tip_offset_mm: 0
    boxes:                       # in T = finger frame turned by pi about z
      - name: screw mount        # xacro origin (0, 18.5, 11) mm, box 22 x 15 x 20 mm
        centre_mm: [0, -18.5, 11]
        size_mm: [22, 15, 20]
      - name: carriage sledge    # xacro origin (0, 6.8, 2.2) mm, box 22 x 8.8 x 3.8 mm
        centre_mm: [0, -6.8, 2.2]
        size_mm: [22, 8.8, 3.8]
      - name: diagonal finger    # xacro origin (0, 15.9, 28.35) mm, rpy (pi/6, 0, 0), box 17.5 x 7 x 23.5 mm
        centre_mm: [0, -15.9, 28.35]
        size_mm: [17.5, 7, 23.5]
        rpy_rad: [-0.5235987755982988, 0, 0]
base_boxes:                      # in G
  - name: hand
    centre_mm: [-0.01, -1.78, -38.38]
    size_mm: [63.26, 204.42, 91.88]
