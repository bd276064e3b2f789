# dcada command-line tool
