# Rethink Robotics Baxter electric parallel gripper: finger travel, the four finger slots on the
# gripper base, narrow or wide fingers, and convex boxes for collision checks. Schema:
# docs/verification.md ("Gripper models"). Copy this file to describe another parallel gripper.
#
# Frames (mm). G, the gripper frame: Rethink's <side>_gripper endpoint frame, y along the finger
# motion (the left finger on +y), z from the palm toward the fingertips; it lies on the mid-plane
# between the fingers, level with the tip frames' origins. T, a finger's tip frame (the frame of the
# tip meshes and of templates/mounts/baxter_electric.yaml): x across the finger, y toward the
# object, z along the finger. The right finger's T is G moved to y = -offset; the left finger's T is
# turned half a turn about z and moved to y = +offset, with
#   offset = tip_offset_mm + slot_step_mm * (slot - 1) + travel,  travel in finger_travel_mm.
#
# Numbers from RethinkRobotics/baxter_common 1.2.0 (rethink_ee_description):
# - rethink_electric_gripper.xacro: finger joints at y = -/+(11 - 9.5 (slot - 1)) mm, z = 20 mm on
#   the base, prismatic 0 ... 20.833 mm each (mimic), so the stroke is 41.67 mm and each slot moves the
#   opening range by 19 mm; the endpoint frame at z = finger_length + 20 = 95 mm.
# - standard_narrow.xacro / standard_wide.xacro: tip frame at y = reflect * finger_width,
#   z = finger_length = 75 mm in the finger frame (finger_width 17.25 / 55.03 mm), so the tip frame
#   sits 17.25 - 11 = 6.25 mm (narrow) or 55.03 - 11 = 44.03 mm (wide) off the mid-plane in slot 1
#   with the fingers closed. Collision boxes (finger box 10 x 13.5 x 75 at z = 40, knuckle box
#   10 x (finger_width + 32.75) x 17 at z = 8.3 of the finger frame), re-expressed in T (both fingers
#   give the same boxes in their own T: the left finger's frame and visual are turned by pi).
# - the base link's collision cylinder (r 29 mm, 100 mm long along y) as its bounding box.
# The tips themselves (body and pad) come from the tip: templates/mounts/ or the tip's STL.
tipforge_gripper: 1
name: baxter_electric
description: >-
  Baxter electric gripper with standard fingers: each finger travels 0 ... 20.833 mm, the finger
  slots 1 ... 4 on the base move the opening range in 19 mm steps.
mount: baxter_electric           # mount template the tips slide onto (templates/mounts/)
finger_travel_mm: [0, 20.833]    # each finger, from closed (0) outward
# Grip force per finger (N), the pull test's F (docs/stability.md): the finger joints' effort limit,
# <limit effort="20.0"> on both prismatic joints of rethink_electric_gripper.xacro.
grip_force_n: 20
slots:
  count: 4
  step_mm: 9.5                   # each finger sits 9.5 mm further out per slot
  default: 2                     # the usual slot (stock tips: pad-to-pad about 17 ... 59 mm)
fingers:
  default: narrow
  narrow:
    description: standard_narrow finger
    tip_offset_mm: 6.25          # |y| of T in G, slot 1, closed
    boxes:                       # in T
      - name: finger
        centre_mm: [0, 0, -35]
        size_mm: [10, 13.5, 75]
      - name: knuckle
        centre_mm: [5, 20.25, -66.7]
        size_mm: [10, 50, 17]
  wide:
    description: standard_wide finger
    tip_offset_mm: 44.03
    boxes:
      - name: finger
        centre_mm: [0, 0, -35]
        size_mm: [10, 13.5, 75]
      - name: knuckle
        centre_mm: [5, 39.03, -66.7]
        size_mm: [10, 87.78, 17]
base_boxes:                      # in G
  - name: base
    centre_mm: [0, 0, -95]
    size_mm: [58, 100, 58]
