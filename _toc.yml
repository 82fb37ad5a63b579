# Table of contents. A page that exists but is missing here makes the build fail
# (Sphinx: "document isn't included in any toctree", an error under -W).
format: jb-book
root: book/intro
parts:
  - caption: Getting started
    chapters:
      - file: book/how-to-use
      - file: book/notation
  - caption: The two plants
    chapters:
      - file: notebooks/01_two_plants
  - caption: Reference
    chapters:
      - file: book/errata
      - file: book/bibliography
