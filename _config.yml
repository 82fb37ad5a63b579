# Jupyter Book 1 configuration (jupyter-book==1.0.4.post1). The book builds from the
# repository root: `make book`, or `jupyter-book build . -n -W --keep-going`.
title: "Modelling and Controlling Two Real Pendulums"
author: "The pendulum course team"
copyright: "2026"
logo: ""
only_build_toc_files: false   # any page left out of _toc.yml is still read, so Sphinx warns and -W fails

exclude_patterns:
  - .venv
  - .venv/**
  - src
  - src/**
  - tests
  - tests/**
  - _build
  - _build/**
  - benchmarks
  - benchmarks/**
  - .ci
  - .git
  - .pytest_cache
  - "**/.ipynb_checkpoints"
  - README.md
  - node_modules

execute:
  execute_notebooks: force     # every notebook and MyST-NB page is executed on every build
  timeout: 300                 # seconds per cell
  allow_errors: false
  stderr_output: warn          # anything a cell prints to stderr is a warning, so -W fails the build
  run_in_temp: false

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath
    - html_image
    - substitution

bibtex_bibfiles:
  - book/references.bib

html:
  use_issues_button: false
  use_repository_button: false
  use_edit_page_button: false
  home_page_in_navbar: true
  extra_footer: "Built from two student reports (Cintra 2021; Teles et al. 2019), every number recomputed."

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  colab_url: ""
  thebe: false

latex:
  latex_documents:
    targetname: book.tex

sphinx:
  extra_extensions:
    - sphinx_exercise
    - coursekit.sphinx_offline
    - coursekit.sphinx_a11y        # accessibility fixes to the theme's, MyST-NB's and docutils' markup
    - coursekit.sphinx_layout      # pages that fit a phone: wrapping code, tables that say they scroll
  config:
    language: en
    numfig: true
    math_numfig: true
    math_eqref_format: "Eq. ({number})"
    numfig_secnum_depth: 1
    nb_merge_streams: true
    nb_render_markdown_format: myst
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    suppress_warnings: []
    nitpicky: true
    html_context:
      default_mode: light
    html_theme_options:
      use_download_button: true
      use_fullscreen_button: true
      use_sidenotes: false
      navigation_with_keys: false
      show_toc_level: 2
