gesture_add_test(tensor safetensors LIBS gesture_tensor)
