# The tour's jobs, tuned by the application: the subsystem's settings apply to every job.
kind: application
name: tuned_tour
subsystems:
  - name: arm
    set:
      ctl.omega: 25
      traj.duration: 1.0
      home.duration: 1.0
      robot.model: ../../../examples/robots/arm3.urdf
    icons:
      - job: move_to
      - {object: joint_position, value: [0.2, 0.2, 0.2]}
      - job: home
