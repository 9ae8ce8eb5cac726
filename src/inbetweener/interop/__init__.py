"""Other tools' formats in and out: glTF 2.0 (:mod:`.gltf`)."""
