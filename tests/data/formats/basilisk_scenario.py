# Thrusters of a Basilisk scenario (hand-written as Basilisk's example scenarios set them up).
from Basilisk.utilities import simIncludeThruster
from Basilisk.simulation import thrusterDynamicEffector

thFactory = simIncludeThruster.thrusterFactory()
thFactory.create('MOOG_Monarc_1', [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], useMinPulseTime=True)  # the type's 0.9 N, 227.5 s, 20 ms
thFactory.create('MOOG_Monarc_1', [-1.0, 0.0, 0.0], [0.0, -2.0, 0.0], MaxThrust=1.5, label='T2', MinOnTime=0.03)  # no useMinPulseTime: Basilisk zeroes MinOnTime
thFactory.create("Blank_Thruster", [0.0, 0.5, 0.0], [0.0, 0.0, 1.0], MaxThrust=0.25, steadyIsp=60.0,
                 MinOnTime=0.05, useMinPulseTime=True)
thrusterSet = thrusterDynamicEffector.ThrusterDynamicEffector()
# thFactory.addToSpacecraft("ACS Thrusters", thrusterSet, scObject)
