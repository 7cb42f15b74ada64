"""Reference motion: clips as hooks that advance with each world (one clip, several gaits), the
robots' shipped clips, and tracking of a clip in the world (DeepMimic / ADD)."""
