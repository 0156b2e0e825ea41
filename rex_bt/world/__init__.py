"""World files: what REX may know (SiteSpec, UtilityMap) and the GroundTruth.

Also units, geometry, input limits and random worlds.
"""
