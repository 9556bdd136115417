site_name: crease
site_description: >-
  Elastic creases and furrows: simulation, theory and image analysis after Karpitschka, Eggers,
  Pandey & Snoeijer, "Cusp-shaped elastic creases and furrows", PRL 2017.
docs_dir: docs
site_dir: site
strict: true
validation:
  links:
    anchors: warn
    unrecognized_links: warn

# docs/notes/ keeps the measurement logs of how the results were found; it is not part of the site
exclude_docs: |
  notes/
  hooks/

hooks:
  - docs/hooks/options.py

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - navigation.indexes
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
      accent: indigo

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.snippets:
      base_path: [!relative $config_dir]
      check_paths: true
  - pymdownx.arithmatex:
      generic: true

extra_css:
  - stylesheets/extra.css

extra_javascript:
  - javascripts/mathjax.js
  - https://unpkg.com/mathjax@3/es5/tex-mml-chtml.js

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: false
            show_root_toc_entry: false
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true

nav:
  - Home: index.md
  - Install: install.md
  - Tutorials:
      - tutorials/index.md
      - crease reproduce: tutorials/reproduce.md
      - crease furrow: tutorials/furrow.md
      - crease fold: tutorials/fold.md
      - crease cycle: tutorials/cycle.md
      - crease theory: tutorials/theory.md
      - crease analyze: tutorials/analyze.md
      - crease synth: tutorials/synth.md
      - crease run: tutorials/run.md
  - Physics and method: method.md
  - Theory:
      - Overview: theory.md
      - Cusp exponents: theory-cusp-exponents.md
  - Image analysis: experiment.md
  - Run directory: run-directory.md
  - Studies on Dask: study.md
  - Results:
      - The paper, reproduced: results.md
      - The crease: crease.md
      - The furrow: furrow.md
      - The hysteresis loop: cycle.md
      - The flat layer's instability: stability.md
      - The bent block: bend.md
      - Other solids: materials.md
      - Adhesion and capillarity: adhesion.md
  - Known limits: limits.md
  - API reference:
      - api/index.md
      - crease.fe.newton: api/fe-newton.md
      - crease.fe.body: api/fe-body.md
      - crease.fe.continuation: api/fe-continuation.md
      - crease.fe.contact: api/fe-contact.md
      - crease.fe.stability: api/fe-stability.md
      - crease.fe.materials: api/fe-materials.md
      - crease.fold.observables: api/fold-observables.md
      - crease.job: api/job.md
      - crease.params: api/params.md
      - crease.io: api/io.md
      - crease.theory.similarity: api/theory-similarity.md
      - crease.theory.exponents: api/theory-exponents.md
      - crease.theory.fold_solution: api/theory-fold-solution.md
      - crease.theory.fits: api/theory-fits.md
      - crease.theory.layer: api/theory-layer.md
      - crease.analysis.furrow: api/analysis-furrow.md
      - crease.analysis.block: api/analysis-block.md
      - crease.reproduce: api/reproduce.md
      - crease.study: api/study.md
