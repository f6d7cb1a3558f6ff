# Mean time-to-transit per region of interest, seconds (thesis fig. 5.8; DESIGN.md section 6).
# Regions: far left, far right, left, right, centre; -1 = missing (too few features).
std_msgs/Header header
uint32 height
uint32 width
float32 tau_fl
float32 tau_fr
float32 tau_l
float32 tau_r
float32 tau_c
# taunav's additions (the fields above are the thesis's, unchanged): the frame's per-feature
# taus, region by region, which a Controller pools over its sense phase (the one pooling rule
# of every taunav consumer: docs/ros.md). regions and counts have one length; dt is the
# OpticalFlow's: the samples measured the interval (stamp - dt, stamp].
float32 dt
string[] regions
uint32[] counts
float32[] samples
