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

/// Every text file of the repository under `dir`, recursively.
fn text_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            text_files(&path, out);
        } else if path.extension().is_some_and(|e| ["rs", "md", "toml"].contains(&e.to_str().unwrap())) {
            out.push(path);
        }
    }
}

#[test]
fn the_project_cites_no_file_a_user_of_the_repository_does_not_have() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("README.md"), root.join("Cargo.toml")];
    for dir in ["book/src", "core", "plugins", "src", "scenarios", "tests", "benches", "examples"] {
        text_files(&root.join(dir), &mut files);
    }
    // Spelt in pieces, so that this file does not find itself.
    let forbidden = [["DESIGN", ".md"].concat(), ["shared", "/data"].concat(), ["the ", "seed's"].concat()];
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap().to_lowercase();
        for word in &forbidden {
            assert!(!text.contains(&word.to_lowercase()), "{} cites `{word}`", file.display());
        }
    }
    assert!(files.len() > 50, "{} files", files.len());
}
