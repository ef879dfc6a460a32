# Renderer tests: golden images in tests/golden (scripts/regen-goldens rewrites them).
mrqp_add_test(test_caption test_caption.cpp LIBS mrqp_sim)
mrqp_add_test(test_video test_video.cpp LIBS mrqp_sim)
mrqp_add_test(test_segments test_segments.cpp LIBS mrqp_sim)
mrqp_add_test(test_render test_render.cpp render_scenes.cpp LIBS mrqp_sim mrqp_test_support)
target_compile_definitions(test_render PRIVATE MRQP_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden")

# Previews at 640×480 for people to look at (not a test): render_preview [folder].
add_executable(render_preview render_preview.cpp render_scenes.cpp)
target_link_libraries(render_preview PRIVATE mrqp_sim mrqp_test_support mrqp_warnings)
