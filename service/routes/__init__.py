"""One router per concern, each with its prefix and tags."""
