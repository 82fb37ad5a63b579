# Table of contents. A page that exists but is missing here makes the build fail
# (Sphinx: "document isn't included in any toctree", an error under -W).
format: jb-book
root: book/intro
parts:
  - caption: Getting started
    chapters:
      - file: book/students
      - file: book/instructors
      - file: book/notation
  - caption: The two plants
    chapters:
      - file: notebooks/01_two_plants
  - caption: The two-wheeled inverted pendulum
    chapters:
      - file: notebooks/02_twip_newton_euler
      - file: notebooks/03_twip_linearization
      - file: notebooks/04_twip_open_closed_loop
  - caption: Control of the robot
    chapters:
      - file: notebooks/05_root_locus_design
      - file: notebooks/06_discrete_pid
      - file: notebooks/07_firmware_twin
      - file: notebooks/08_state_space
      - file: notebooks/09_estimation
      - file: notebooks/10_balancing
  - caption: The propeller pendulum
    chapters:
      - file: notebooks/11_propeller_model
      - file: notebooks/12_propeller_tuning
  - caption: Reference
    chapters:
      - file: book/glossary
      - file: book/errata
      - file: book/bibliography
