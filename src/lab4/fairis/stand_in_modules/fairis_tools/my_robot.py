"""Stand-in for FAIRIS-Lite's fairis_tools/my_robot.py: MyRobot of the generation this run drives."""
from lab4.fairis.generations import stock_my_robot

MyRobot = stock_my_robot()
