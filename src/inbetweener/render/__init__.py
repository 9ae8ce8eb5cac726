"""The renderer: a scene's properties at some times in, RGBA pixels out (skia); see :mod:`.raster`
for the drawing and :mod:`.camera` for the projection of cards in 3-D."""
