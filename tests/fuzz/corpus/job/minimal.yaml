tipforge_job: 1
objects: [{shape: cone, name: c-1, unit: mm}]
