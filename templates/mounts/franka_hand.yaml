# Franka Emika hand: a printed finger that replaces the whole stock finger, screwed to the finger
# carriage. Schema: docs/mounts.md ("Block mounts"). All lengths in mm.
#
# Frames. L, the finger link frame of franka_description (robot_ee/franka_hand): the finger moves
# along +y of L as the hand opens, the stock rubber tip grasps with its -y face (y = -0.02 mm) and
# the finger points along +z. T, tipforge's tip frame (x across, y toward the object, z along the
# finger), is L turned by pi about z: p_T = (-x, -y, z) of L. link_frame gives T in L, so the STL is
# written in L and drops into franka_description as the finger's mesh.
#
# Body, from the xacro's collision boxes of the finger (re-expressed in T):
# - screw mount, box 22 x 15 x 20 at (0, 18.5, 11) of L;
# - carriage sledge, box 22 x 8.8 x 3.8 at (0, 6.8, 2.2) of L;
# - diagonal finger, box 17.5 x 7 x 23.5 at (0, 15.9, 28.35) of L, rpy (pi/6, 0, 0) (-pi/6 in T);
# - the rubber tip, box 17.5 x 15.2 x 18.5 at (0, 7.58, 45.25) of L: y -0.02 ... 15.18 of L. Our
#   base is that box from its back (y 15.18 of L) to 5.12 mm behind its grasping face, and the
#   designed pad fills the rest, so a flat pad's face is the stock face: the grasp centre and the
#   opening range stay those of the stock finger.
# finger.dae (visual, metres, Z up, no node transforms) agrees: rubber tip x -8.93 ... 8.93,
# y -0.08 ... 10.91, z 36.09 ... 53.9 of L; finger body x -10.5 ... 10.5, y 2.48 ... 26.35.
# The screw holes do not show in the coarse visual mesh: two M3 clearance holes from the screw
# mount's outer face (y -26 of T) toward the carriage, with counterbores for the heads. Their
# position, diameter and counterbore are DEFAULTS, not measured: check them against your carriage
# (override block.holes in a copy of this file).
tipforge_mount: 1
name: franka_hand
kind: block
description: >-
  Franka Emika hand, replacement finger: screw mount, carriage sledge and diagonal finger from the
  xacro's collision boxes, the designed pad where the stock rubber tip grasps.
tip_frame: franka_description <arm>_leftfinger / _rightfinger link, turned by pi about z

link_frame:                  # T in L (p_L = R p_T + origin)
  origin_mm: [0, 0, 0]
  x_axis: [-1, 0, 0]
  y_axis: [0, -1, 0]
  z_axis: [0, 0, 1]

block:
  base_centre_mm: [0, -10.14, 45.25]   # y -15.18 ... -5.10, x and z those of the rubber tip
  base_size_mm: [17.5, 10.08, 18.5]
  boxes:
    - name: screw mount
      centre_mm: [0, -18.5, 11]
      size_mm: [22, 15, 20]
    - name: carriage sledge
      centre_mm: [0, -6.8, 2.2]
      size_mm: [22, 8.8, 3.8]
    - name: diagonal finger
      centre_mm: [0, -15.9, 28.35]
      size_mm: [17.5, 7, 23.5]
      rpy_rad: [-0.5235987755982988, 0, 0]
  holes:                     # defaults, see above
    - name: screw 1
      start_mm: [-5.5, -26, 6]
      axis: [0, 1, 0]
      diameter_mm: 3.4
      depth_mm: 15
      counterbore_diameter_mm: 6.0
      counterbore_depth_mm: 3.5
    - name: screw 2
      start_mm: [5.5, -26, 6]
      axis: [0, 1, 0]
      diameter_mm: 3.4
      depth_mm: 15
      counterbore_diameter_mm: 6.0
      counterbore_depth_mm: 3.5

# The maker's finger mesh for `tipforge mount-check`: finger.dae as assimp reads it (the file is
# Z_UP and assimp turns it Y_UP: (x, y, z) of L become (x, z, -y)), so its frame M has these axes
# in T. The printed finger replaces the whole stock finger: nothing of that mesh stays to check.
fit:
  mesh_origin_mm: [0, 0, 0]
  mesh_x_axis: [-1, 0, 0]
  mesh_y_axis: [0, 0, 1]
  mesh_z_axis: [0, 1, 0]
  replaced_min_mm: [-40, -40, -40]
  replaced_max_mm: [40, 40, 100]
  clearance_mm: 0

slot:
  min_wall_mm: 1.5           # material kept under the pad (holes must stay this far below the base's front)

pad:                         # the stock rubber tip's grasping face, 17.5 x 18.5 mm (xacro box x and z)
  width_mm: 17.5
  length_mm: 18.5
  max_height_mm: 12.0
  min_height_mm: 0.1

# F in T: Z^F = +y (toward the object), Y^F = +z (along the finger), X^F = -x. The origin, a flat
# pad's contact point, is the centre of the stock rubber tip's grasping face (y -0.02 of L).
fingertip_frame:
  origin_mm: [0, 0.02, 45.25]
  x_axis: [-1, 0, 0]
  y_axis: [0, 0, 1]
  z_axis: [0, 1, 0]
