# tipforge job: example grasps imported from files (docs/job-file.md, "Grasp files").
# The box's grasps come from a grasp planner's 4x4 poses (ACRONYM's Franka-hand layout, metres);
# the cylinder's from a JSON file of contacts and one pose with its opening width.
tipforge_job: 1
seed: 1

objects:
  - shape: box                        # 40 x 30 x 50 mm
    grasps_file:
      path: acronym_box.csv
      unit: m
      pose:
        closing: x                    # the Franka hand's fingers close along its x
        approach: z                   # and point along its z
        contact_centre: [0, 0, 0.1034]  # midway between the pads, in the hand frame (m)
  - shape: cylinder                   # r 20 mm, h 50 mm
    grasps_file: cylinder.json        # tipforge's gripper frame: closing y, approach z

grasping:
  min_opening: 20
  max_opening: 60

cluster:
  k_max: 4
