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
# sqrt never sees a negative argument here; without errno handling the compiler may vectorise
# it (results unchanged: -fno-math-errno only drops the errno write).
target_compile_options(rbslam_vision PRIVATE -fno-math-errno)
