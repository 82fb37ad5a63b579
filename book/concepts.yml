# The course's concept map (issue 21): what each chapter teaches and what it uses.
#
# tests/test_concepts.py reads this file with the book's order from _toc.yml and checks that
#  - every chapter is listed, and a concept is taught by one chapter at most (one that no chapter
#    teaches yet makes each of its uses a violation);
#  - a chapter's `uses` holds every concept whose `signs` (regular expressions, case-insensitive)
#    occur in its prose or code, outside the sentences that only point to another chapter
#    ({doc} or {ref} links) and outside the exercises' solutions; a declared use must be a concept;
#  - every concept a chapter uses is taught by that chapter or an earlier one, except the pairs in
#    `known_order_violations`, the backlog of the reordering: the test fails on a new violation
#    and on a listed one that has gone, so the list only shrinks;
#  - every concept with a `glossary` entry is defined in book/glossary.md, and its first use in
#    the book's order is a {term} link to that definition.
#
# Portuguese terms (`pt`) are the sources' words, for Brazilian readers.

concepts:
  moment-of-inertia:
    term: moment of inertia
    pt: momento de inércia
    signs: ['moment of inertia', 'parallel-axis']
  second-order-system:
    term: damping ratio
    pt: fator de amortecimento
    signs: ['damping ratio', 'natural frequency']
    glossary: true
  newton-euler:
    term: Newton–Euler equations
    signs: ['Newton.Euler']
  lagrange:
    term: Lagrange's equations
    signs: ['Lagrang']
  linearization:
    term: linearization
    pt: linearização
    signs: ['lineari[sz]']
    glossary: true
  laplace:
    term: Laplace transform
    pt: transformada de Laplace
    signs: ['Laplace']
  transfer-function:
    term: transfer function
    pt: função de transferência
    signs: ['transfer function']
    glossary: true
  poles-stability:
    term: right half-plane
    pt: semiplano direito
    signs: ['right half-plane', 'left half-plane']
    glossary: true
  closed-loop:
    term: closed loop
    pt: malha fechada
    signs: ['closed loop', 'closed-loop']
    glossary: true
  pid:
    term: PID controller
    pt: controlador PID
    signs: ['\bPID\b']
  root-locus:
    term: root locus
    pt: lugar das raízes
    signs: ['root locus', 'root-locus', 'root_locus']
    glossary: true
  angle-condition:
    term: angle condition
    pt: condição de fase
    signs: ['angle condition']
    glossary: true
  magnitude-condition:
    term: magnitude condition
    pt: condição de módulo
    signs: ['magnitude condition']
    glossary: true
  step-metrics:
    term: settling time
    pt: tempo de acomodação
    signs: ['overshoot', 'settling time']
    glossary: true
  steady-state-error:
    term: steady-state error
    pt: erro de regime permanente
    signs: ['steady-state error']
  biproper:
    term: biproper
    signs: ['biproper']
    glossary: true
  relative-degree:
    term: relative degree
    signs: ['relative degree']
    glossary: true
  hidden-pole:
    term: hidden pole
    signs: ['hidden pole', 'hidden from the tilt', 'as seen from the tilt']
    glossary: true
  zero-order-hold:
    term: zero-order hold
    pt: segurador de ordem zero
    signs: ['zero-order hold', 'zero-order-hold', '"zoh"']
    glossary: true
  z-plane:
    term: unit circle
    signs: ['unit circle', 'z-plane', '\|z\|']
    glossary: true
  sample-time:
    term: sample time
    pt: período de amostragem
    signs: ['sample time', 'sample period', 'sampled loop']
    glossary: true
  tustin:
    term: Tustin's rule
    signs: ['Tustin']
    glossary: true
  difference-equation:
    term: difference equation
    pt: equação de diferenças
    signs: ['difference equation']
    glossary: true
  nyquist-frequency:
    term: Nyquist frequency
    signs: ['Nyquist frequency']
    glossary: true
  processor-in-the-loop:
    term: processor in the loop
    pt: processador no laço
    signs: ['processor in the loop', 'processor-in-the-loop']
  complementary-filter:
    term: complementary filter
    pt: filtro complementar
    signs: ['complementary filter']
    glossary: true
  specific-force:
    term: specific force
    signs: ['specific force']
    glossary: true
  quantization:
    term: quantization
    pt: quantização
    signs: ['quantiz']
    glossary: true
  saturation:
    term: saturation
    pt: saturação
    signs: ['saturat']
    glossary: true
  integrator-windup:
    term: integrator windup
    signs: ['wind up', 'winds up', 'windup']
    glossary: true
  anti-windup:
    term: anti-windup
    signs: ['anti-windup']
    glossary: true
  limit-cycle:
    term: limit cycle
    pt: ciclo limite
    signs: ['limit cycle']
    glossary: true
  state-space:
    term: state space
    pt: espaço de estados
    signs: ['state space', 'state-space']
    glossary: true
  controllability:
    term: controllability
    pt: controlabilidade
    signs: ['controllab']
  lqr:
    term: LQR
    signs: ['\bLQR\b', 'Riccati']
    glossary: true
  brysons-rule:
    term: Bryson's rule
    signs: ['Bryson']
    glossary: true
  estimator:
    term: estimator
    pt: observador
    signs: ['Kalman', 'estimator', 'observer']
    glossary: true
  system-type:
    term: system type
    signs: ['type 0', 'type-0', 'system type']
    glossary: true
  bode:
    term: Bode plot
    pt: diagrama de Bode
    signs: ['\bBode\b']
    glossary: true
  gain-margin:
    term: gain margin
    pt: margem de ganho
    signs: ['gain margin', 'phase margin', 'stability_margins']
    glossary: true
  crossover:
    term: crossover frequency
    signs: ['crossover']
    glossary: true
  nyquist-plot:
    term: Nyquist plot
    signs: ['Nyquist(?! frequency)', 'nyquist_plot']
    glossary: true
  sensitivity:
    term: sensitivity function
    pt: função de sensibilidade
    signs: ['\|S\|', 'sensitivity function']
    glossary: true
  sensitivity-functions:
    term: four sensitivity functions
    pt: funções de sensibilidade
    signs: ['four sensitivity functions', '\|PS\|', '\|CS\|']
    glossary: true
  bode-integral:
    term: Bode's sensitivity integral
    pt: integral de sensibilidade de Bode
    signs: ["Bode's sensitivity integral", '(?<!-)waterbed']
    glossary: true
  crossover-window:
    term: crossover window
    pt: janela de cruzamento
    signs: ['crossover window']
    glossary: true
  ziegler-nichols:
    term: Ziegler–Nichols rules
    signs: ['Ziegler']
  observability:
    term: observability
    pt: observabilidade
    signs: ['observab']
    glossary: true
  parity-interlacing:
    term: parity interlacing property
    signs: ['parity interlacing', 'strongly stabiliz', 'strong stabiliz']
    glossary: true
  pole-placement:
    term: pole placement
    pt: alocação de polos
    signs: ['pole placement', 'pole-placement']
  lead-lag:
    term: lead-lag compensator
    pt: compensador avanço-atraso
    signs: ['lead-lag']

chapters:
  notebooks/01_two_plants:
    teaches: [moment-of-inertia, second-order-system]
    uses: []
  notebooks/02_twip_newton_euler:
    teaches: [newton-euler, lagrange]
    uses: []
  notebooks/03_twip_linearization:
    teaches: [linearization, laplace, transfer-function, closed-loop, pid, zero-order-hold,
              z-plane, sample-time, difference-equation]
    uses: []
  notebooks/04_twip_open_closed_loop:
    teaches: [poles-stability, root-locus, hidden-pole]
    uses: [closed-loop, laplace, pid, sample-time, transfer-function, z-plane,
           zero-order-hold]
  notebooks/05_root_locus_design:
    teaches: [angle-condition, magnitude-condition, step-metrics, steady-state-error, biproper,
              relative-degree]
    uses: [closed-loop, difference-equation, hidden-pole, pid, poles-stability, root-locus, sample-time,
           second-order-system, z-plane, zero-order-hold]
  notebooks/06_discrete_pid:
    teaches: [tustin]
    uses: [closed-loop, difference-equation, hidden-pole, pid, relative-degree,
           sample-time, step-metrics, z-plane, zero-order-hold]
  notebooks/07_firmware_twin:
    teaches: [complementary-filter, specific-force, quantization, saturation, integrator-windup, anti-windup,
              limit-cycle]
    uses: [difference-equation, linearization, pid, sample-time, step-metrics, z-plane]
  notebooks/08_state_space:
    teaches: [state-space, controllability, pole-placement, lqr, brysons-rule]
    uses: [closed-loop, linearization, pid, sample-time, second-order-system, step-metrics,
           transfer-function, z-plane, zero-order-hold]
  notebooks/09_estimation:
    teaches: [estimator, observability, parity-interlacing, crossover]
    uses: [closed-loop, complementary-filter, hidden-pole, lqr, pid, pole-placement, poles-stability,
           sample-time, specific-force, state-space, transfer-function, tustin, zero-order-hold]
  notebooks/10_balancing:
    teaches: [system-type, nyquist-frequency, bode, gain-margin, nyquist-plot, sensitivity,
              sensitivity-functions, bode-integral, crossover-window, processor-in-the-loop]
    uses: [angle-condition, brysons-rule, closed-loop, complementary-filter, controllability, crossover,
           estimator, hidden-pole, lqr, observability, relative-degree,
           linearization, magnitude-condition, pid, poles-stability, root-locus, sample-time,
           second-order-system, state-space, steady-state-error, step-metrics,
           transfer-function, tustin, z-plane, zero-order-hold]
  notebooks/11_propeller_model:
    teaches: []
    uses: [closed-loop, laplace, linearization, pid, pole-placement, poles-stability,
           sample-time, second-order-system, state-space, step-metrics, transfer-function]
  notebooks/12_propeller_tuning:
    teaches: [ziegler-nichols, lead-lag]
    uses: [bode, closed-loop, controllability, crossover, gain-margin, nyquist-plot, pid, pole-placement, poles-stability, root-locus,
           sample-time, second-order-system, steady-state-error, step-metrics, z-plane]

# chapter: the concepts it uses before any chapter teaches them (the reordering's backlog;
# it only shrinks, see the top)
known_order_violations: {}
