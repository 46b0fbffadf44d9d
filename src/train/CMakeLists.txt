# Training and evaluation. gesture_train_data (GL-free, no torch): the BEAT2 reader, the BEAT-format corpus
# generator, model input features, metrics, evaluation and the Table I sweep (its training step is a parameter,
# train::TrainModel in torch builds). gesture_train adds the libtorch trainer when GESTURE_WITH_TORCH is
# ON; without it gesture_train is an interface target over the data part (the CLI then explains how to enable
# training) so `gesture eval` works in every build.
add_library(gesture_train_data STATIC beat2.cc corpus_generator.cc metrics.cc features.cc evaluation.cc sweep.cc
            train_report.cc)
target_link_libraries(gesture_train_data
  PUBLIC gesture_predictor gesture_speech gesture_text gesture_core
  PRIVATE nlohmann_json::nlohmann_json)

if(GESTURE_WITH_TORCH)
  find_package(Torch REQUIRED)
  # Torch code lives in these translation units only: each takes ~30 s to compile. torch_bench.cc: the libtorch
  # forward timing of `gesture bench`.
  # torch_allocator.cc: the caching CPU allocator of a training run (no torch compile cost: c10 only).
  add_library(gesture_train STATIC torch_model.cc torch_trainer.cc torch_bench.cc torch_allocator.cc)
  target_link_libraries(gesture_train PUBLIC gesture_train_data gesture_predictor gesture_core
                        PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
  # libtorch's headers are not -Wpedantic clean; keep our warnings for our code only.
  target_include_directories(gesture_train SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  target_compile_definitions(gesture_train PUBLIC GESTURE_HAVE_TORCH=1)
  # oneDNN (libtorch's own dependency; headers from Debian's libdnnl-dev): the trainer's matmuls through
  # dnnl_sgemm, whose AVX-512 kernels run ~2x OpenBLAS's on this machine (docs/training.md#throughput).
  # Without it the same math runs through libtorch's matmul.
  find_path(GESTURE_DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.h)
  find_library(GESTURE_DNNL_LIBRARY dnnl)
  if(GESTURE_DNNL_INCLUDE_DIR AND GESTURE_DNNL_LIBRARY)
    target_include_directories(gesture_train SYSTEM PRIVATE ${GESTURE_DNNL_INCLUDE_DIR})
    target_link_libraries(gesture_train PRIVATE ${GESTURE_DNNL_LIBRARY})
    target_compile_definitions(gesture_train PRIVATE GESTURE_HAVE_DNNL=1)
  else()
    message(STATUS "oneDNN headers (libdnnl-dev) not found: the trainer uses libtorch's matmul (slower)")
  endif()
else()
  add_library(gesture_train INTERFACE)
  target_link_libraries(gesture_train INTERFACE gesture_train_data)
endif()
