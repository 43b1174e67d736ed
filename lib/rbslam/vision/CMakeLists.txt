rbslam_add_module(vision SOURCES
  feature_tracker.cc
  feature_tracker.h
  image.cc
  image.h
  image_view.h
  lucas_kanade.cc
  lucas_kanade.h
  pyramid.cc
  pyramid.h
  shi_tomasi.cc
  shi_tomasi.h
  DEPS rbslam_base rbslam_geometry
)
