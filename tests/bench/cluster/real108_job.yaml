# Job of the 108-area clustering benchmark (real108_upper.inc): 6 automatic grasps on each of five
# built-in training shapes (all but the cone, which gives no grasp in the
# opening range) and four YCB objects of ../shared/data (2 areas per grasp). Regenerate:
# tipforge cluster tests/bench/cluster/real108_job.yaml --out DIR, then
# tests/bench/cluster/extract_upper.py DIR/clusters.json > tests/bench/cluster/real108_upper.inc
tipforge_job: 1
seed: 1

objects:
  - shape: box
    auto: 6
  - shape: cylinder
    auto: 6
  - shape: sphere
    auto: 6
  - shape: triangular_prism
    auto: 6
  - shape: hexagonal_prism
    auto: 6
  - {name: banana, mesh: ../../../../shared/data/objects/YcbBanana.obj, unit: m, auto: 6}
  - {name: mustard, mesh: ../../../../shared/data/objects/YcbMustardBottle.obj, unit: m, auto: 6}
  - {name: gelatin_box, mesh: ../../../../shared/data/objects/YcbGelatinBox.obj, unit: m, auto: 6}
  - {name: power_drill, mesh: ../../../../shared/data/objects/YcbPowerDrill.obj, unit: m, auto: 6}

grasping:
  min_opening: 20
  max_opening: 60

cluster:
  k_max: 6
