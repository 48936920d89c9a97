model:
	type: "\xff"
