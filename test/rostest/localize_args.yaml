# A params:= file for localize_args.test, as `rosrun lab4 calibrate` writes one: it goes over
# config/localize.yaml.
range_noise: 0.08
bearing_noise_deg: 2.5
