//! The book's generated pages are in step with the code.

#[test]
fn the_plugin_reference_in_the_book_is_generated_from_the_descriptors() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("book/src/reference/plugins.md");
    let on_disk = std::fs::read_to_string(&path).unwrap();
    assert!(
        on_disk == hexopt::commands::plugins_markdown(),
        "book/src/reference/plugins.md is stale: run `cargo run --release -- plugins --markdown > book/src/reference/plugins.md`"
    );
}
