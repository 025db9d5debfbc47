// Appended after emscripten's module factory (--extern-post-js): makes the file an ES module.
export default createSalientModule;
