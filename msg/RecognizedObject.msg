# One object reported by the simulated camera's recognition (Webots Camera Recognition Object).
geometry_msgs/Point position     # cylinder axis point relative to the camera: x forward, y left, z up (m)
geometry_msgs/Vector3 size       # object size (m): diameter, diameter, height
int32[2] position_on_image       # pixel (u from the left, v from the top)
int32[2] size_on_image           # pixel width, height
float64[3] colors                # r, g, b in 0..1
string model                     # e.g. "landmark"
int32 id                         # the landmark's number, 1.. in the world file's order
