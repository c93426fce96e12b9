# Rethink Robotics Baxter electric parallel gripper, standard_narrow finger: a printed fingertip that
# slides onto the I-beam rail at the finger's end. Schema: docs/mounts.md (copy this file to describe
# another gripper). All lengths in mm, in Rethink's tip frame T: x across the finger, y from the
# finger face toward the object, z along the finger toward its end; T sits at y = -17.25, z = 75 mm
# in the right finger's frame (standard_narrow.xacro, finger_tip joint, reflect = -1).
tipforge_mount: 1
name: baxter_electric
description: >-
  Baxter electric gripper, standard_narrow finger, inner grasp. Rail measured by slicing
  standard_narrow.STL (release 1.2.0 of rethink_ee_description) placed as the xacro files say; the
  slot is the rail offset by the clearance, with 45-degree chamfers for the web gussets and a
  full-length channel for the ridge near the finger's end. The slot is designed line to line
  (clearance 0) for TPU 95A, whose printed slot comes out smaller and grips the rail; a rigid
  print wants slot.clearance_mm 0.2 and fit.clearance_mm 0.1 (docs/printing.md).
tip_frame: Rethink tip frame <side>_gripper_<r|l>_finger_tip (x across, y toward the object, z along the finger)

rail:
  centre_x_mm: -0.545        # the rail's mid-plane is 0.545 mm off the finger's x = 0
  web_width_mm: 2.52
  gusset_mm: 1.70            # 45° gussets web/flange at 41-44 and 55-58 mm along the finger
  flange_width_mm: 8.99
  flange_bottom_y_mm: 3.12   # finger y -14.13
  flange_top_y_mm: 5.635     # finger y -11.615
  ridge_width_mm: 2.49       # ridge on the flange's outer face, 69.8-71.8 mm along the finger
  ridge_height_mm: 1.18      # top at finger y -10.436
  back_limit_y_mm: -0.20     # tip of the gussets on the finger's other flange (finger y -17.45)
  end_z_mm: -2.10            # the finger ends at 72.90 mm in its frame

# The maker's finger mesh for `tipforge mount-check`: standard_narrow.STL in the right finger's
# frame, which has T's axes with T at (0, -17.25, 75) mm (standard_narrow.xacro, finger_tip joint,
# reflect = -1); the tip slides onto it, so the whole finger is checked. Stated clearance: the slot's
# (0) less the rail's measured tolerance: the mesh's ridge edge stands 0.057 mm out of the
# template's envelope, so the designed slot may overlap the mesh by up to 0.1 mm (a press fit;
# docs/mounts.md, "Fit").
fit:
  mesh_origin_mm: [0, 17.25, -75]
  mesh_x_axis: [1, 0, 0]
  mesh_y_axis: [0, 1, 0]
  mesh_z_axis: [0, 0, 1]
  clearance_mm: -0.1

slot:
  clearance_mm: 0.0          # signed, per side, as designed; TPU 95A: 0 (docs/printing.md), rigid: 0.2
  neck_depth_mm: 2.6         # lip thickness behind the flange, as the stock tip
  cap_mm: 3.0                # closed top resting on the finger's end
  min_wall_mm: 1.5           # over the ridge channel, and at the slot's sides

body:
  width_mm: 15.0
  length_mm: 36.0

pad:
  width_mm: 15.0
  length_mm: 20.0
  max_height_mm: 12.0        # highest pad point above the body's front face (>= the job's cuboid depth h + pad.min_height_mm)
  min_height_mm: 0.1         # lowest pad point above the body's front face

# Fingertip frame F in T: Z^F (pad normal, toward the object) = +y, Y^F (finger direction t) = +z,
# X^F = Y^F x Z^F = -x. The origin, the contact point of a flat tip, is centred on the rail, 0.2 mm
# above the body's middle, 0.885 mm above the body's front face (2.39 mm of material over the ridge
# channel, 3.57 mm over the chamber with the default clearance 0; 0.685, 2.19 and 3.37 mm with a
# rigid print's 0.2).
fingertip_frame:
  origin_mm: [-0.545, 9.2, -16.9]
  x_axis: [-1, 0, 0]
  y_axis: [0, 0, 1]
  z_axis: [0, 1, 0]
