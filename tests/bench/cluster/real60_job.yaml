# Job of the 60-area clustering benchmark (real60_upper.inc): 3 automatic grasps on each of ten
# training meshes, the six built-in shapes and four YCB objects of ../shared/data (2 areas per
# grasp). Regenerate: tipforge cluster tests/bench/cluster/real60_job.yaml --out DIR, then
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
  - shape: cone
    auto: 3
  - shape: triangular_prism
    auto: 3
  - shape: hexagonal_prism
    auto: 3
  - {name: banana, mesh: ../../../../shared/data/objects/YcbBanana.obj, unit: m, auto: 3}
  - {name: mustard, mesh: ../../../../shared/data/objects/YcbMustardBottle.obj, unit: m, auto: 3}
  - {name: soup_can, mesh: ../../../../shared/data/objects/YcbTomatoSoupCan.obj, unit: m, auto: 3}
  - {name: gelatin_box, mesh: ../../../../shared/data/objects/YcbGelatinBox.obj, unit: m, auto: 3}

grasping:
  min_opening: 20
  max_opening: 60

cluster:
  k_max: 6
