"""What the supervisor believes about the site: known objects, identity, domains (paper 3.2.1)."""
