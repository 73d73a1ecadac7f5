# Tests of coverage/ are added here.
