# yaml-language-server: $schema=../../../schemas/application.schema.json
# The tour as it was before issue 18, on joint_pid (pid_*.job.yaml), for the plot tests.
kind: application
name: pid_tour
summary: Visit three joint positions, pausing at each, and return home.
subsystems:
  - name: arm
    icons:
      - job: pid_move_to
      - {object: joint_position, value: [0.6, -0.4, 0.9]}
      - job: pid_hold
      - {object: duration, value: 0.5}
      - job: pid_move_to
      - {object: joint_position, value: [-0.5, 0.3, -0.6]}
      - job: pid_hold
      - {object: duration, value: 0.5}
      - job: pid_move_to
      - {object: joint_position, value: [0.3, 0.8, 0.2]}
      - job: pid_home
