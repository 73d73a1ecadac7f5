vantage_test(canvas_tests SOURCES canvas_test.cpp LIBS vantage::canvas)
