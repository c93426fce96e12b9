# Job of the 60-area clustering benchmark (real60_upper.inc): 3 automatic grasps on each of ten
# training meshes: five built-in shapes (the cone gives no grasp in the opening range), four YCB
# objects and Hoppe's fandisk (about 50 mm at unit 10) of ../shared/data (2 areas per grasp).
# Regenerate: tipforge cluster tests/bench/cluster/real60_job.yaml --out DIR, then
# tests/bench/cluster/extract_upper.py DIR/clusters.json > tests/bench/cluster/real60_upper.inc
tipforge_job: 1
seed: 1

objects:
  - shape: box
    auto: 3
  - shape: cylinder
    auto: 3
  - shape: sphere
    auto: 3
  - shape: triangular_prism
    auto: 3
  - shape: hexagonal_prism
    auto: 3
  - {name: banana, mesh: ../../../../shared/data/objects/YcbBanana.obj, unit: m, auto: 3}
  - {name: mustard, mesh: ../../../../shared/data/objects/YcbMustardBottle.obj, unit: m, auto: 3}
  - {name: power_drill, mesh: ../../../../shared/data/objects/YcbPowerDrill.obj, unit: m, auto: 3}
  - {name: fandisk, mesh: ../../../../shared/data/objects/fandisk.obj, unit: 10, auto: 3}
  - {name: gelatin_box, mesh: ../../../../shared/data/objects/YcbGelatinBox.obj, unit: m, auto: 3}

grasping:
  min_opening: 20
  max_opening: 60

cluster:
  k_max: 6
