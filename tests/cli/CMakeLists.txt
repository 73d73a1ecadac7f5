# Tests of cli/ are added here.
