# A W&B Sweep over the step size and a fixed exploration rate on CliffWalking.
# It ships inside the package: `python -m qlearn_helpers sweep` writes it out as
# cliffwalking.yaml wherever qlearn-course is installed (Colab too); a clone also has it
# as sweeps/cliffwalking.yaml. Needs a W&B account (the W&B server coordinates sweeps):
#   wandb login
#   wandb sweep cliffwalking.yaml             # prints a sweep id
#   wandb agent <entity>/<project>/<sweep id> # on as many machines as you like
# Each agent runs the course's own command with one combination of the values below.
# With --decay-rate 0, epsilon stays at --max-epsilon for the whole run.
program: qlearn_helpers
method: grid
metric:
  name: eval/mean_reward
  goal: maximize
parameters:
  learning-rate:
    values: [0.1, 0.3, 0.5, 0.7, 0.9]
  max-epsilon:
    values: [0.01, 0.05, 0.1, 0.2, 0.4]
  min-epsilon:
    value: 0.0
  decay-rate:
    value: 0.0
  discount-factor:
    value: 1.0
  episodes:
    value: 500
  max-steps:
    value: 1000
  seed:
    values: [0, 1, 2]
command:
  - ${env}
  - ${interpreter}
  - -m
  - qlearn_helpers
  - train
  - --no-progress
  - --wandb
  - online
  - ${args}
