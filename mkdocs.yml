site_name: sphcore
site_description: Coarse-to-fine SPH studies with a numba SPH core and a Snakemake workflow
repo_url: https://github.com/sphcore/sphcore
docs_dir: docs
site_dir: site
theme:
  name: material
  features: [navigation.sections, content.code.copy]
hooks:
  - docs/hooks.py
exclude_docs: |
  hooks.py
  keys.py
markdown_extensions:
  - tables
  - toc: {permalink: true}
  - admonition
nav:
  - Home: index.md
  - Using sphcore:
      - The command line: cli.md
      - Scenes: scenes.md
      - Walls (DBC, mDBC): walls.md
      - Particle shifting: shifting.md
      - Open boundaries: open-boundaries.md
      - Gauges and monitors: gauges.md
      - Initial conditions from a previous run: init-from.md
      - Outputs: outputs.md
      - Runs on a GPU: gpu.md
  - Workflow:
      - The workflow and its studies: workflow.md
      - Study configuration: config.md
      - The shipped studies: studies.md
      - SLURM: slurm.md
  - Reference:
      - Scene keys: reference/scene.md
      - Study keys: reference/study.md
      - Physics: physics.md
      - Architecture: architecture.md
  - Validation:
      - validation.md
      - Dam break: validation/dam_break.md
      - Still water: validation/hydrostatic_tank.md
      - Poiseuille and Couette: validation/poiseuille_couette.md
      - Free sloshing: validation/sloshing.md
      - Taylor-Green vortex: validation/taylor_green.md
      - Cylinder wake: validation/cylinder_wake.md
      - Schafer-Turek: validation/schafer_turek.md
      - Open Poiseuille: validation/open_poiseuille.md
      - Open channel: validation/open_channel.md
      - Reach over a bump: validation/channel_obstacle.md
      - Coarse to fine: validation/coarse_to_fine.md
  - Performance: performance.md
