# Robotiq 2F-85: a printed pad that replaces the stock pad of the fingertip link, on a base plate
# screwed to the link's front face. Schema: docs/mounts.md ("Block mounts"). All lengths in mm.
#
# Frames. L, robotiq_85_left_finger_tip_link of robotiq_description (PickNikRobotics/
# ros2_robotiq_gripper 3b6cf8f): x along the finger motion (the pad grasps with its -x face), z along
# the finger; the link keeps the base's axes at every opening (four-bar). T, tipforge's tip frame
# (x across, y toward the object, z along the finger), is L turned by pi/2 about z: p_T = (y, -x, z)
# of L. link_frame gives T in L, so the STL is written in L (the left fingertip link; the right link
# is its mirror image in the maker's files).
#
# Stock pad, measured on left_finger_tip.stl (collision, closed; metres x 1000): the pad's grasping
# face is the plane x = -25.26 of L, flat over y -11.8 ... 10.2 and z 13.02 ... 51.02 (rounded below
# z 13), and the pad stands 4.96 mm proud of the link's front face at x = -20.3 (where the link widens
# to y -14.3 ... 12.7). The left link's mesh sits 0.8 mm off its own y = 0 (so does its inertial
# origin; the right link's does not): our plate and pad are centred on y = 0 of the link instead
# (T: x -11 ... 11, z 13.02 ... 51.02), so the same tip turned by pi fits the right link, whose
# mesh is the left one mirrored, as tipforge places finger 1. The plate stands 0.1 mm in front of
# the link's face (the fit clearance) and reaches to 2 mm behind the stock grasping face; the
# designed pad fills the rest, so a flat pad's face is the stock face.
# Screw holes: two blind holes from the plate's back for M3 thread-forming screws through the link.
# Their position and size are DEFAULTS, not from Robotiq's documentation: check them against your
# fingertips (override block.holes in a copy of this file).
tipforge_mount: 1
name: robotiq_2f85
kind: block
description: >-
  Robotiq 2F-85, replacement pad on a base plate screwed to the fingertip link where the stock pad
  sits.
tip_frame: robotiq_description robotiq_85_left_finger_tip_link, turned by pi/2 about z

link_frame:                  # T in L (p_L = R p_T + origin)
  origin_mm: [0, 0, 0]
  x_axis: [0, 1, 0]
  y_axis: [-1, 0, 0]
  z_axis: [0, 0, 1]

block:
  base_centre_mm: [0, 21.83, 32.02]  # x -11 ... 11, y 20.4 ... 23.26, z 13.02 ... 51.02
  base_size_mm: [22.0, 2.86, 38.0]
  holes:                     # defaults, see above
    - name: screw 1
      start_mm: [0, 20.4, 20.0]
      axis: [0, 1, 0]
      diameter_mm: 2.5
      depth_mm: 1.8
    - name: screw 2
      start_mm: [0, 20.4, 44.0]
      axis: [0, 1, 0]
      diameter_mm: 2.5
      depth_mm: 1.8

# The maker's fingertip link mesh for `tipforge mount-check`: left_finger_tip.stl in L (the
# default frame). The stock pad (in front of the link's face, y > 20.35 of T, above the lip at
# z < 10.3) is what our tip replaces; the rest of the link must keep the clearance.
fit:
  replaced_min_mm: [-20, 20.35, 10.3]
  replaced_max_mm: [20, 40, 60]
  clearance_mm: 0.1

slot:
  min_wall_mm: 1.0           # material kept under the pad, above the holes

pad:                         # the stock pad's flat face, 22 x 38 mm (centred on the link)
  width_mm: 22.0
  length_mm: 38.0
  max_height_mm: 12.0
  min_height_mm: 0.1

# F in T: Z^F = +y, Y^F = +z, X^F = -x; the origin is on the stock pad's grasping face, on the
# link's mid-plane (0.8 mm off the face's centre, see above).
fingertip_frame:
  origin_mm: [0, 25.26, 32.02]
  x_axis: [-1, 0, 0]
  y_axis: [0, 0, 1]
  z_axis: [0, 1, 0]
