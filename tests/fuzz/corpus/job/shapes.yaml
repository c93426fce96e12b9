tipforge_job: 1
seed: 7
objects:
  - shape: box
    grasps:
      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1], label: &faces faces}
      - c1: [-20, -15, 25]
        c2: [20, -15, 25]
        t: [0, 1, 1]
        label: *faces
  - shape: sphere
    auto: 3
fingertip: {width: 14, length: 22.5, depth: 8, sampling: 0.4, blue_noise: true}
grasping: {min_opening: 20, max_opening: 60, antipodal_tolerance: 0.2, snap_warning: 1, snap_limit: 4, min_area_points: 5}
cluster: {k_max: 4, k: 2, search: uniform_cost, node_limit: 1000, time_limit: 2}
fit: {parameterisation: paper, resolution: 0.5, max_outer_rounds: 3, max_inner_evaluations: 10, outer_tolerance: 0.01, smoothness: 0.1}
solid: {resolution: 0.2, thin_wall: fail, overrides: {slot.clearance: -0.1}}
