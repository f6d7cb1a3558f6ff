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
# OpticalFlow's: the samples measured the interval (stamp - dt, stamp]. unmeasured counts the
# frame's features without a sample (tau undefined: zero flow, e.g. a feature still within the
# image noise; or a tau outside every region): with sum(counts) they are the features the
# camera saw, so a robot standing still in front of texture is seen, not blind (0 = blind).
float32 dt
string[] regions
uint32[] counts
float32[] samples
uint32 unmeasured
# Per region (same order as regions; empty = not measured): the frame's features whose flow
# points towards the principal point, something moving on its own (a static surface seen while
# driving straight flows away from it); the Controller waits for an object coming into its path
# (docs/control.md, "Moving objects").
uint32[] approaching
