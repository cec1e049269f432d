# The state of cmpcc_node after each planner step (and when an input is refused).
Header header
# waiting, hovering, flying, fallback, completed
string state
# reference, corridor or odometry: the first input still missing ("" when none is)
string waiting_for
# why the latest step did not use its own solve, or why an input was refused ("" when fine)
string reason
# trajectory_flag of the latest command (quadrotor_msgs/PositionCommand's constants)
uint8 trajectory_flag
# solved, previous_plan, reinitialized or stop
string plan_source
# the solver's status text
string solver_status
float64 solve_time_us
float64 step_time_us
int32 iterations
float64 reference_time
float64 contouring_distance
float64 max_tube_slack
geometry_msgs/Vector3 disturbance_estimate
int64 steps
int64 fallbacks
int64 failed_solves
int64 stops
# estimates the controller did not use (NaN or Inf, stale, frozen)
int64 rejected_estimates
# odometry dropped before the controller (the wrong frame)
int64 odometry_rejected
int64 odometry_received
int64 references_received
int64 corridors_received
# paths or corridors refused as malformed (the previous one stays in use)
int64 inputs_refused
