# @package _global_
# The learned best on depth images: in each of paper.simulators that renders (MuJoCo, PyBullet), collect
# 1000 train episodes at +-10 cm with the depth camera (sensors=depth), train F1, F2 and F3 on
# them, and sweep RandNoProgress, RandProgress, LearnedF1, LearnedF2 and LearnedF3 over
# +-0/2/5/10/15 cm on 100 test environments. Writes outputs/paper/<task>/images_report.md.
# The default camera frames the cabinet door; for another skill set sensors.position and
# sensors.look_at in paper.camera (conf/experiment/paper.yaml).
defaults:
  - paper
  - override /job: images
name: images
