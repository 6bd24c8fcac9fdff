# rosdep keys that package.xml uses and the ROS rosdep database (ros/rosdistro rosdep/*.yaml)
# does not define. Named after the rosdistro convention for PyPI packages (python3-<name>-pip);
# each installs the PyPI distribution that setup.py names. Register this file once per machine:
#
#   echo "yaml file://$PWD/config/rosdep/baja.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/50-baja.list
#   rosdep update
#
# Every other key in package.xml is a ROS package of the Jazzy distribution or a key of the
# ROS database (python3-numpy, python3-numba, python3-can, python3-rosbags-pip, ...).
python3-foxglove-sdk-pip:
  debian:
    pip:
      packages: [foxglove-sdk]
  ubuntu:
    pip:
      packages: [foxglove-sdk]
python3-mcap-pip:
  debian:
    pip:
      packages: [mcap]
  ubuntu:
    pip:
      packages: [mcap]
python3-shtab-pip:
  debian:
    pip:
      packages: [shtab]
  ubuntu:
    pip:
      packages: [shtab]
python3-dask-distributed-pip:
  debian:
    pip:
      packages: ['dask[distributed]']
  ubuntu:
    pip:
      packages: ['dask[distributed]']
python3-zstandard-pip:
  debian:
    pip:
      packages: [zstandard]
  ubuntu:
    pip:
      packages: [zstandard]
python3-lz4-pip:
  debian:
    pip:
      packages: [lz4]
  ubuntu:
    pip:
      packages: [lz4]
python3-pycrg-pip:
  debian:
    pip:
      packages: [pycrg]
  ubuntu:
    pip:
      packages: [pycrg]
python3-libfaketime-pip:
  debian:
    pip:
      packages: [libfaketime]
  ubuntu:
    pip:
      packages: [libfaketime]
