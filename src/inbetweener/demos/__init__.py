"""Demo scenes: the chapter's worked project (falling leaves and petals), generated as scene models."""
