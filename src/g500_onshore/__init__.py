"""g500_onshore: onshore GNC for the Girona500 AUV (Villa et al. 2021, Appl. Sci. 11, 11891).

Layers (dependencies point one way, nothing below ``ros/`` imports rospy):
``ros/`` and ``cli`` -> ``trials/`` -> ``gnc/`` -> ``vehicle/`` -> ``params``, ``records``, ``geometry``,
``interfaces``.
"""
__version__ = "0.1.0"
