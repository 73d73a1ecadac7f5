# Tests of runtime/ are added here.
