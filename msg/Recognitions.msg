# Everything the camera recognises in one simulation step.
Header header
RecognizedObject[] objects
