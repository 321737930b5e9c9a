# Reliability: power loss of the log writer, resource caps of the readers
# (peak memory of crafted files), the core's bounded resources (stack per
# function, no recursion, a bare-metal build's sizes) and the soak.
tl_add_checks(LIBS travlearn_log travlearn_eval)
tl_add_scripts()
