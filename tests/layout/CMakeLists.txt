# Tests of layout/ are added here.
