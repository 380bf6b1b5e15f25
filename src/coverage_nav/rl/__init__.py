"""The RL local planner (Leiva & Ruiz-del-Solar 2024, arXiv 2405.09760), ROS-free.

observation  the policy's input, made the same way from the simulator's rays and from a
             real flat cloud (sector ranges, goal, carrot on the path, velocity)
path         the geodesic path on an occupancy grid that gives the carrot
worlds       randomised training worlds (walls, passages, boxes, cylinders, people)
env          the vectorised gymnasium environment over those worlds
teacher      the scripted policy whose actions are the imitation signal
sac_il       SAC with behaviour cloning, modulated by the measured success rate
train        the training loop: checkpoints, CSV log, evaluation on held-back worlds
policy       the trained actor for inference (rl_controller node, benchmarks)
"""
