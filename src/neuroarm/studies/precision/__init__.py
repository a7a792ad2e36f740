"""Is the float32 network the same science as float64?"""
