"""Tool geometry, rates and local planners."""
