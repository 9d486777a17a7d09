# yaml-language-server: $schema=../../../schemas/job.schema.json
# faulty_move with on_error: wait: a task suspended by an unrecovered error holds
# the arm (only critical tasks cycle) until the operator clears it.
# move_to with a fault-injection task between the controller and the robot:
# pid's torques go through `fault` (modules/fault) on their way to the robot.
# The fault is chosen at run time: --set fault.kind=nan (see modules/fault/fault.c).
kind: job
name: faulty_move_wait
summary: faulty_move, with job control waiting for the operator when a task is suspended.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../examples/robots/arm3.urdf}
  - task: traj
    module: joint_traj
    set: {duration: 1.5}
  - task: pid
    module: joint_pid
    set: {kp: 400, kd: 4, ki: 2000}
    rename: {tau: tau_pid}
  - task: fault
    module: fault
    rename: {x_in: tau_pid, x_out: tau}
post:
  until: traj_done
  timeout: 10
on_error: wait
