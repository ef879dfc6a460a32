# Reports and videos of real runs (report.html, video.mp4), opened in headless Chromium.
mrqp_add_test(test_report test_report.cpp LIBS mrqp_run)
